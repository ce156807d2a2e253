"""Flow regime of a rotating drum: slipping, slumping, rolling, cascading, cataracting, centrifuging.

The classification follows the scheme of Mellmann (2001, Powder Technol. 118, 251-270, "The
transverse motion of solids in rotating cylinders -- forms of motion and transition behavior"):
Froude-number bands for the forms of motion of a bed that is carried by the wall, a wall-friction
criterion for slipping, and the transition to centrifuging. What could and could not be checked
against the original is marked in each docstring and in docs/models/analytic.md. In short:

* The Froude bands (:data:`MELLMANN_FROUDE_BANDS`) are the ones attributed to Mellmann's Table 1
  (slipping Fr < 1e-4, slumping 1e-5..1e-3, rolling 1e-4..1e-2, cascading 1e-3..1e-1, cataracting
  0.1..1, centrifuging >= 1), unverified; of them only the rolling band 1e-4 < Fr < 1e-2 was read in
  a citing source (Oba & Otsuki 2024, arXiv 2407.19466, citing Mellmann). The original paper could
  not be read from here.
* Mellmann's own transition equations (slipping/slumping, slumping/rolling, cascading/cataracting)
  could not be read; drumflow uses, and names, these instead:

  - slipping: :func:`critical_wall_friction` -- a torque and vertical-force balance on the rigid bed
    segment lifted to its avalanche angle (drumflow's derivation; not Mellmann's equation);
  - slumping/rolling: the band overlap, shifted with particle size by the similarity of Henein,
    Brimacombe & Watkinson (1983, Metall. Trans. B 14, 191: bed behaviour scales with
    Fr (D/d)^(1/2) and the fill -- read in the paper's abstract); the reference d/D at which the
    bands apply unshifted is an assumption (:data:`HENEIN_REFERENCE_PARTICLE_TO_DRUM_RATIO`);
  - cataracting/centrifuging: the fill-dependent critical speed of Juarez, Chen & Lueptow (2011,
    New J. Phys. 13, 053055; abstract read: omega_c proportional to (1 - fill)^(-1/4)), normalised
    to the single-grain limit (:func:`centrifuging_froude`).

* Where two bands overlap, the result carries ``transition=True`` and both candidates; the label
  inside an overlap is the nearer band (the boundary is the geometric midpoint of the overlap), so
  labels stay ordered in Fr.

Inputs are drumflow's Fr = omega^2 R / g (:func:`drumflow.core.numbers.froude_number`). For a submerged
bed 001 finds the buoyancy-corrected Fr*^2 = Fr rho_s / (rho_s - rho_f) the better ordering
variable (001 eq 15); pass it as ``froude`` to classify on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drumflow.models.analytic.scaling import _segment_half_angle_array, _segment_half_angle_scalar
from drumflow.case.materials import get_material

#: The forms of motion, in the order of increasing Froude number. Integer codes are the indices.
REGIMES: tuple[str, ...] = ("slipping", "slumping", "rolling", "cascading", "cataracting", "centrifuging")
REGIME_CODES: dict[str, int] = {name: code for code, name in enumerate(REGIMES)}

#: Mellmann (2001) Table 1 Froude bands (lower, upper) as attributed to it (unverified, except
#: rolling, cited by Oba & Otsuki 2024). drumflow reads slumping as extending down to Fr -> 0
#: for a bed that does not slip (a bed turned ever more slowly still avalanches intermittently), and
#: replaces the fixed centrifuging edge Fr = 1 by the fill-dependent one of Juarez et al. (2011).
MELLMANN_FROUDE_BANDS: dict[str, tuple[float, float]] = {
    "slipping": (0.0, 1e-4),
    "slumping": (1e-5, 1e-3),
    "rolling": (1e-4, 1e-2),
    "cascading": (1e-3, 1e-1),
    "cataracting": (1e-1, 1.0),
    "centrifuging": (1.0, math.inf),
}

#: Particle-to-drum diameter ratio d/D at which the slumping/rolling overlap is taken as Mellmann's
#: unshifted 1e-4 <= Fr <= 1e-3. An assumption (the order of d/D of the pilot kilns and laboratory
#: drums behind the bands); the Henein similarity shifts the overlap by sqrt((d/D) / this).
HENEIN_REFERENCE_PARTICLE_TO_DRUM_RATIO = 0.01

#: Default avalanche angle of the bed for the slipping balance: theta_start = atan(mu_d) of 001's
#: glass beads (Table III, mu_d = 0.64; 001 sec. II B: mu_d = tan(theta_start)), 32.6 deg.
DEFAULT_BED_FRICTION_ANGLE_RAD = math.atan(get_material("glass").mu_d)

_SLUMPING_ROLLING = (MELLMANN_FROUDE_BANDS["rolling"][0], MELLMANN_FROUDE_BANDS["slumping"][1])
_ROLLING_CASCADING = (MELLMANN_FROUDE_BANDS["cascading"][0], MELLMANN_FROUDE_BANDS["rolling"][1])
_CASCADING_CATARACTING = MELLMANN_FROUDE_BANDS["cataracting"][0]
_CODE = REGIME_CODES


# ------------------------------------------------------------------------------- criteria
def centrifuging_froude(fill, particle_to_drum_diameter_ratio=0.0):
    """Critical Froude number for centrifuging of the whole charge, Fr_c = (1 - fill)^(-1/2) / (1 - d/D).

    Juarez, Chen & Lueptow (2011), abstract: the critical rotation speed is proportional to
    (1 - fill)^(-1/4), so Fr_c = omega_c^2 R / g is proportional to (1 - fill)^(-1/2); for dry
    systems the particle size does not matter below 75 % fill. drumflow normalises the law to the
    single-grain limit fill -> 0, omega_c^2 (R - d/2) = g (:func:`drumflow.core.numbers.critical_speed_rad_s`),
    hence the factor 1 / (1 - d/D). The prefactor of Juarez's fit, their angle-of-repose and
    density-difference corrections and the wall-friction requirement were not read (unverified).
    """
    return 1.0 / (np.sqrt(1.0 - fill) * (1.0 - particle_to_drum_diameter_ratio))


def single_grain_centrifuging_froude(particle_to_drum_diameter_ratio=0.0):
    """Fr at which one grain on the wall centrifuges: R / (R - d/2) = 1 / (1 - d/D) (classical).

    Between this and :func:`centrifuging_froude` an outer ring of grains may ride with the wall while
    the bulk still cataracts; drumflow flags that window as a transition.
    """
    return 1.0 / (1.0 - particle_to_drum_diameter_ratio)


def henein_shift(particle_to_drum_diameter_ratio, reference_ratio=HENEIN_REFERENCE_PARTICLE_TO_DRUM_RATIO):
    """Factor sqrt((d/D) / (d/D)_ref) that moves the slumping/rolling overlap (Henein et al. 1983).

    Henein, Brimacombe & Watkinson (1983) abstract: scaling bed behaviour across particle size and
    drum diameter requires similar Fr (D/d)^(1/2) and fill, so a transition Froude number scales as
    (d/D)^(1/2). ``reference_ratio=None`` switches the shift off (factor 1).
    """
    if reference_ratio is None:
        return 1.0
    return np.sqrt(particle_to_drum_diameter_ratio / reference_ratio)


def _segment_factors(eps):
    """c = r_s/R (centroid radius of the segment) and c*k for the uniform and hydrostatic wall loads."""
    s = np.sin(eps)
    c_eps = np.cos(eps)
    area = eps - s * c_eps  # segment area / R^2
    centroid = 2.0 * s**3 / (3.0 * area)
    ck_uniform = centroid * s / eps
    ck_hydrostatic = s**3 / (3.0 * (s - eps * c_eps))
    return centroid, ck_uniform, ck_hydrostatic


def _segment_factors_scalar(eps: float):
    s = math.sin(eps)
    c_eps = math.cos(eps)
    area = eps - s * c_eps
    centroid = 2.0 * s**3 / (3.0 * area)
    return centroid, centroid * s / eps, s**3 / (3.0 * (s - eps * c_eps))


def critical_wall_friction(fill, bed_friction_angle_rad=DEFAULT_BED_FRICTION_ANGLE_RAD, froude=0.0):
    """Critical wall-friction coefficient below which the bed slips on the wall: (low, mid, high).

    Derivation (drumflow's; NOT Mellmann's own equation, which could not be read). The bed at rest is a circular segment of half-angle eps (2 eps - sin 2 eps =
    2 pi fill). The wall lifts it as a rigid body; it avalanches once its surface reaches the
    avalanche angle theta (``bed_friction_angle_rad``, e.g. atan(mu_d) = theta_start of 001). It
    slips instead if, before that, the wall friction cannot hold it:

    * torque about the axis: wall normal forces point at the axis, so only friction balances the
      weight's lever: mu_W R sum(n) = W r_s sin theta, r_s/R = c = 2 sin^3 eps / (3 (eps - sin eps
      cos eps)) the segment's centroid radius (taking sum(n) = W here would give the first
      estimate mu_W,c ~ c sin theta);
    * vertical force: the normal forces and the friction carry the weight and the vertical part of
      the centrifugal load W Fr c cos theta (radial, so torque-free). With a wall load of assumed
      shape, <cos phi> = k cos theta and <sin phi> = k sin theta over the wetted arc, so

        mu_W,c = c k sin(theta) cos(theta) / (1 + c Fr cos(theta) - c k sin(theta)^2).

    A thin bed (c = k = 1) recovers a block on the wall, mu_W,c = sin theta / (cos theta + Fr)
    (tan theta at rest). k depends on how the load spreads along the wall: uniform load gives
    c k = 2 sin^4 eps / (3 eps (eps - sin eps cos eps)) (the low estimate), a hydrostatic load
    (normal stress proportional to depth) c k = sin^3 eps / (3 (sin eps - eps cos eps)) (the high
    one). ``mid`` is their geometric mean, the label boundary; between low and high the result is a
    transition. Works on floats and arrays (broadcast).
    """
    if np.ndim(fill) == 0 and np.ndim(bed_friction_angle_rad) == 0 and np.ndim(froude) == 0:
        return _critical_wall_friction_scalar(float(fill), float(bed_friction_angle_rad), float(froude))
    eps = _segment_half_angle_array(np.asarray(fill, dtype=float))
    centroid, ck_uniform, ck_hydro = _segment_factors(eps)
    sin_t = np.sin(bed_friction_angle_rad)
    cos_t = np.cos(bed_friction_angle_rad)
    lift = 1.0 + centroid * froude * cos_t
    low = ck_uniform * sin_t * cos_t / (lift - ck_uniform * sin_t * sin_t)
    high = ck_hydro * sin_t * cos_t / (lift - ck_hydro * sin_t * sin_t)
    return low, np.sqrt(low * high), high


def _critical_wall_friction_scalar(fill: float, angle: float, froude: float):
    eps = _segment_half_angle_scalar(fill)
    centroid, ck_uniform, ck_hydro = _segment_factors_scalar(eps)
    sin_t = math.sin(angle)
    cos_t = math.cos(angle)
    lift = 1.0 + centroid * froude * cos_t
    low = ck_uniform * sin_t * cos_t / (lift - ck_uniform * sin_t * sin_t)
    high = ck_hydro * sin_t * cos_t / (lift - ck_hydro * sin_t * sin_t)
    return low, math.sqrt(low * high), high


def slipping_froude_limit(fill, wall_friction, bed_friction_angle_rad=DEFAULT_BED_FRICTION_ANGLE_RAD):
    """Froude number below which the bed slips (mu_W < mid of :func:`critical_wall_friction`).

    The centrifugal load raises the wall's grip, so the mid critical friction falls with Fr and
    slipping ends at one Froude number. Solving sqrt(low(Fr) high(Fr)) = mu_W, both of the form
    A / (B + x) with x = c Fr cos theta, is a quadratic in x. 0 where the bed does not slip at rest;
    +inf for a frictionless wall. Floats or arrays.
    """
    fill_arr = np.asarray(fill, dtype=float)
    eps = _segment_half_angle_array(np.atleast_1d(fill_arr))
    centroid, ck_uniform, ck_hydro = _segment_factors(eps)
    sin_t = np.sin(bed_friction_angle_rad)
    cos_t = np.cos(bed_friction_angle_rad)
    a_low, b_low = ck_uniform * sin_t * cos_t, 1.0 - ck_uniform * sin_t**2
    a_high, b_high = ck_hydro * sin_t * cos_t, 1.0 - ck_hydro * sin_t**2
    mu = np.asarray(wall_friction, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        product = a_low * a_high / mu**2
        x = 0.5 * (-(b_low + b_high) + np.sqrt((b_low - b_high) ** 2 + 4.0 * product))
        limit = np.where(mu > 0.0, np.maximum(x, 0.0) / (centroid * cos_t), np.inf)
    limit = limit.reshape(np.broadcast_shapes(fill_arr.shape, mu.shape, np.shape(bed_friction_angle_rad)))
    return float(limit) if limit.ndim == 0 else limit


def _band_windows(ratio, henein_reference_ratio):
    """(lo, boundary, hi) of the slumping/rolling and rolling/cascading overlaps, scalar inputs."""
    shift = 1.0 if henein_reference_ratio is None else math.sqrt(ratio / henein_reference_ratio)
    sr_lo, sr_hi = _SLUMPING_ROLLING[0] * shift, _SLUMPING_ROLLING[1] * shift
    rc_lo, rc_hi = _ROLLING_CASCADING
    sr_mid = math.sqrt(sr_lo * sr_hi)
    rc_mid = max(math.sqrt(rc_lo * rc_hi), sr_mid)
    return (sr_lo, sr_mid, sr_hi), (rc_lo, rc_mid, rc_hi)


# ---------------------------------------------------------------------------------- result
@dataclass(frozen=True)
class RegimeResult:
    """The regime of one operating point.

    regime: one of :data:`REGIMES`; transition: the point lies where two bands or criteria overlap;
    candidates: every regime whose band or criterion admits the point, in :data:`REGIMES` order;
    froude: the Fr classified; critical_froude: the centrifuging Fr_c at this fill
    (:func:`centrifuging_froude`); critical_wall_friction: the slipping threshold (mid) at this
    point; reasons: which criterion decided, with its source.
    """

    regime: str
    transition: bool
    candidates: tuple[str, ...]
    froude: float
    critical_froude: float
    critical_wall_friction: float
    reasons: tuple[str, ...]

    @property
    def code(self) -> int:
        """Index of :attr:`regime` in :data:`REGIMES` (the codes of :func:`classify_regime_grid`)."""
        return REGIME_CODES[self.regime]

    def to_dict(self) -> dict:
        return {
            "regime": self.regime,
            "transition": self.transition,
            "candidates": list(self.candidates),
            "froude": self.froude,
            "critical_froude": self.critical_froude,
            "critical_wall_friction": self.critical_wall_friction,
            "reasons": list(self.reasons),
        }


def _check_scalar_inputs(froude, fill, wall_friction, ratio, angle):
    if not (math.isfinite(froude) and froude >= 0.0):
        raise ValueError(f"froude must be finite and >= 0, got {froude!r}")
    if not (0.0 < fill < 1.0):
        raise ValueError(f"fill must lie in (0, 1) (bulk fill degree of the drum at rest), got {fill!r}")
    if not (math.isfinite(wall_friction) and wall_friction >= 0.0):
        raise ValueError(f"wall_friction must be a finite coefficient >= 0, got {wall_friction!r}")
    if not (0.0 < ratio < 1.0):
        raise ValueError(f"particle_to_drum_diameter_ratio must lie in (0, 1), got {ratio!r}")
    if not (0.0 < angle < 0.5 * math.pi):
        raise ValueError(f"bed_friction_angle_rad must lie in (0, pi/2) rad, got {angle!r}")


def classify_regime(
    froude: float,
    fill: float,
    wall_friction: float,
    particle_to_drum_diameter_ratio: float,
    bed_friction_angle_rad: float = DEFAULT_BED_FRICTION_ANGLE_RAD,
    henein_reference_ratio: float | None = HENEIN_REFERENCE_PARTICLE_TO_DRUM_RATIO,
) -> RegimeResult:
    """Classify one operating point (see the module docstring for the criteria and their sources).

    froude: Fr = omega^2 R / g; fill: bulk fill degree at rest in (0, 1); wall_friction: Coulomb
    coefficient between grains and drum wall; particle_to_drum_diameter_ratio: d/D in (0, 1);
    bed_friction_angle_rad: angle at which the bed avalanches (theta_start = atan(mu_d)), used by
    the slipping balance; henein_reference_ratio: d/D at which the slumping/rolling overlap is
    Mellmann's unshifted one (None: no particle-size shift).

    Order of decision: (1) centrifuging if Fr >= Fr_c(fill, d/D) (Juarez et al. 2011);
    (2) slipping if wall_friction < mu_W,c (torque/force balance, :func:`critical_wall_friction`);
    (3) otherwise the Mellmann Froude band, the nearer band inside an overlap.
    """
    froude = float(froude)
    fill = float(fill)
    wall_friction = float(wall_friction)
    ratio = float(particle_to_drum_diameter_ratio)
    angle = float(bed_friction_angle_rad)
    _check_scalar_inputs(froude, fill, wall_friction, ratio, angle)
    if henein_reference_ratio is not None and not henein_reference_ratio > 0.0:
        raise ValueError(f"henein_reference_ratio must be > 0 or None, got {henein_reference_ratio!r}")

    fr_c = 1.0 / (math.sqrt(1.0 - fill) * (1.0 - ratio))
    fr_single = 1.0 / (1.0 - ratio)
    mu_low, mu_mid, mu_high = _critical_wall_friction_scalar(fill, angle, froude)
    reasons: list[str] = []

    if froude >= fr_c:
        reasons.append(
            f"Fr = {froude:.4g} >= Fr_c = (1 - fill)^(-1/2) / (1 - d/D) = {fr_c:.4g}: centrifuging "
            "[Juarez, Chen & Lueptow 2011, omega_c ~ (1 - fill)^(-1/4); prefactor normalised to the "
            "single-grain limit, unverified]"
        )
        return RegimeResult("centrifuging", False, ("centrifuging",), froude, fr_c, mu_mid, tuple(reasons))

    # The Froude band of a bed carried by the wall.
    (sr_lo, sr_mid, sr_hi), (rc_lo, rc_mid, rc_hi) = _band_windows(ratio, henein_reference_ratio)
    if froude < sr_mid:
        band = "slumping"
    elif froude < rc_mid:
        band = "rolling"
    elif froude < _CASCADING_CATARACTING:
        band = "cascading"
    else:
        band = "cataracting"
    band_candidates = {band}
    if sr_lo <= froude <= sr_hi:
        band_candidates.update(("slumping", "rolling"))
    if rc_lo <= froude <= rc_hi:
        band_candidates.update(("rolling", "cascading"))
    if froude >= fr_single:
        band_candidates.update(("cataracting", "centrifuging"))
    band_transition = len(band_candidates) > 1

    slips = wall_friction < mu_mid
    slip_window = mu_low <= wall_friction < mu_high
    candidates = set(band_candidates)
    if slips:
        candidates = {"slipping"} | (band_candidates if slip_window else set())
        regime = "slipping"
    else:
        regime = band
        if slip_window:
            candidates.add("slipping")
    transition = len(candidates) > 1

    friction_text = (
        f"wall friction {wall_friction:.3g} {'<' if slips else '>='} mu_W,c = {mu_mid:.3g} "
        f"(estimates {mu_low:.3g}-{mu_high:.3g}) for the rigid bed segment lifted to "
        f"{math.degrees(angle):.1f} deg at fill {fill:.3g} [torque + vertical force balance, "
        "drumflow's derivation; Mellmann's own criterion unverified]"
    )
    if slips:
        reasons.append("slipping: " + friction_text)
        if froude >= MELLMANN_FROUDE_BANDS["slipping"][1]:
            reasons.append(
                f"note: Fr = {froude:.4g} lies above Mellmann's slipping band Fr < 1e-4; the friction "
                "balance, which holds at any speed below centrifuging, decides"
            )
    else:
        reasons.append("no slip: " + friction_text)
    band_text = (
        f"Fr = {froude:.4g} in Mellmann (2001) Table 1 band {band}"
        + (f" (overlap with {', '.join(sorted(band_candidates - {band}, key=_CODE.get))})" if band_transition else "")
        + " [bands as attributed to Mellmann, unverified except rolling 1e-4..1e-2 (Oba & Otsuki 2024); "
        "label boundary at the geometric midpoint of each overlap]"
    )
    reasons.append(band_text if not slips else "band if it did not slip: " + band_text)
    if henein_reference_ratio is not None and band in ("slumping", "rolling"):
        reasons.append(
            f"slumping/rolling overlap {sr_lo:.3g}-{sr_hi:.3g} = Mellmann's 1e-4-1e-3 x sqrt((d/D) / "
            f"{henein_reference_ratio:g}) [Henein, Brimacombe & Watkinson 1983 similarity Fr (D/d)^(1/2); "
            "reference d/D assumed]"
        )
    if band == "cataracting" and froude >= fr_single:
        reasons.append(
            f"Fr >= {fr_single:.4g} (single grain on the wall centrifuges) but < Fr_c = {fr_c:.4g} "
            "(whole charge, Juarez et al. 2011): an outer ring may ride with the wall"
        )
    ordered = tuple(sorted(candidates, key=_CODE.get))
    return RegimeResult(regime, transition, ordered, froude, fr_c, mu_mid, tuple(reasons))


def classify_regime_grid(
    froude_array,
    fill_array,
    wall_friction,
    particle_to_drum_diameter_ratio,
    bed_friction_angle_rad=DEFAULT_BED_FRICTION_ANGLE_RAD,
    henein_reference_ratio: float | None = HENEIN_REFERENCE_PARTICLE_TO_DRUM_RATIO,
    return_transition: bool = False,
):
    """Vectorised :func:`classify_regime`: integer codes (indices into :data:`REGIMES`).

    All inputs broadcast against each other (numpy rules), so Fr and fill may be a meshgrid and
    wall_friction, d/D and the bed angle scalars or arrays. Returns an int8 array of the broadcast
    shape, or ``(codes, transition)`` with a bool array when ``return_transition``. Same criteria,
    same result as the scalar function, point by point.
    """
    froude = np.asarray(froude_array, dtype=float)
    fill = np.asarray(fill_array, dtype=float)
    mu_w = np.asarray(wall_friction, dtype=float)
    ratio = np.asarray(particle_to_drum_diameter_ratio, dtype=float)
    angle = np.asarray(bed_friction_angle_rad, dtype=float)
    if not np.all(np.isfinite(froude)) or np.any(froude < 0.0):
        raise ValueError("froude_array must be finite and >= 0")
    if np.any(~(fill > 0.0)) or np.any(~(fill < 1.0)):
        raise ValueError("fill_array must lie in (0, 1)")
    if not np.all(np.isfinite(mu_w)) or np.any(mu_w < 0.0):
        raise ValueError("wall_friction must be finite and >= 0")
    if np.any(~(ratio > 0.0)) or np.any(~(ratio < 1.0)):
        raise ValueError("particle_to_drum_diameter_ratio must lie in (0, 1)")
    if np.any(~(angle > 0.0)) or np.any(~(angle < 0.5 * np.pi)):
        raise ValueError("bed_friction_angle_rad must lie in (0, pi/2)")
    if henein_reference_ratio is not None and not henein_reference_ratio > 0.0:
        raise ValueError(f"henein_reference_ratio must be > 0 or None, got {henein_reference_ratio!r}")
    shape = np.broadcast_shapes(froude.shape, fill.shape, mu_w.shape, ratio.shape, angle.shape)

    fr_c = 1.0 / (np.sqrt(1.0 - fill) * (1.0 - ratio))
    fr_single = 1.0 / (1.0 - ratio)
    # The segment factors depend on fill only: solve on the fill array's own shape, then broadcast.
    eps = _segment_half_angle_array(fill)
    centroid, ck_uniform, ck_hydro = _segment_factors(eps)
    sin_t = np.sin(angle)
    cos_t = np.cos(angle)
    lift = 1.0 + centroid * froude * cos_t
    mu_low = ck_uniform * sin_t * cos_t / (lift - ck_uniform * sin_t * sin_t)
    mu_high = ck_hydro * sin_t * cos_t / (lift - ck_hydro * sin_t * sin_t)
    mu_mid = np.sqrt(mu_low * mu_high)

    shift = henein_shift(ratio, henein_reference_ratio)
    sr_lo = _SLUMPING_ROLLING[0] * shift
    sr_hi = _SLUMPING_ROLLING[1] * shift
    rc_lo, rc_hi = _ROLLING_CASCADING
    sr_mid = np.sqrt(sr_lo * sr_hi)
    rc_mid = np.maximum(math.sqrt(rc_lo * rc_hi), sr_mid)

    band = (
        _CODE["slumping"]
        + (froude >= sr_mid).astype(np.int8)
        + (froude >= rc_mid).astype(np.int8)
        + (froude >= _CASCADING_CATARACTING).astype(np.int8)
    )
    slips = mu_w < mu_mid
    codes = np.where(froude >= fr_c, _CODE["centrifuging"], np.where(slips, _CODE["slipping"], band))
    codes = np.broadcast_to(codes, shape).astype(np.int8)
    if not return_transition:
        return codes
    in_sr = (froude >= sr_lo) & (froude <= sr_hi)
    in_rc = (froude >= rc_lo) & (froude <= rc_hi)
    in_ring = froude >= fr_single
    band_transition = in_sr | in_rc | in_ring
    slip_window = (mu_w >= mu_low) & (mu_w < mu_high)
    transition = np.where(froude >= fr_c, False, np.where(slips, slip_window, band_transition | slip_window))
    return codes, np.broadcast_to(transition, shape).copy()


def regime_names(codes) -> np.ndarray:
    """Regime names of an array of integer codes."""
    return np.asarray(REGIMES, dtype=object)[np.asarray(codes, dtype=int)]


def regime_boundaries(
    fill_array,
    wall_friction,
    particle_to_drum_diameter_ratio,
    bed_friction_angle_rad=DEFAULT_BED_FRICTION_ANGLE_RAD,
    henein_reference_ratio: float | None = HENEIN_REFERENCE_PARTICLE_TO_DRUM_RATIO,
) -> dict[str, np.ndarray]:
    """The analytic boundary lines of the regime map, as Froude numbers along ``fill_array``.

    Keys: ``slumping|rolling`` and ``rolling|cascading`` (label boundaries; ``..._low`` and
    ``..._high`` the overlap edges), ``cascading|cataracting``, ``single_grain_centrifuging``,
    ``centrifuging`` (Juarez) and ``slipping`` (:func:`slipping_froude_limit`, the Fr below which
    the bed slips; 0 where it never does). Each is an array of the shape of ``fill_array``.
    """
    fill = np.asarray(fill_array, dtype=float)
    ones = np.ones_like(fill)
    (sr_lo, sr_mid, sr_hi), (rc_lo, rc_mid, rc_hi) = _band_windows(
        float(particle_to_drum_diameter_ratio), henein_reference_ratio
    )
    return {
        "slipping": np.asarray(slipping_froude_limit(fill, wall_friction, bed_friction_angle_rad)) * ones,
        "slumping|rolling_low": sr_lo * ones,
        "slumping|rolling": sr_mid * ones,
        "slumping|rolling_high": sr_hi * ones,
        "rolling|cascading_low": rc_lo * ones,
        "rolling|cascading": rc_mid * ones,
        "rolling|cascading_high": rc_hi * ones,
        "cascading|cataracting": _CASCADING_CATARACTING * ones,
        "single_grain_centrifuging": single_grain_centrifuging_froude(particle_to_drum_diameter_ratio) * ones,
        "centrifuging": centrifuging_froude(fill, particle_to_drum_diameter_ratio),
    }


__all__ = [
    "DEFAULT_BED_FRICTION_ANGLE_RAD",
    "HENEIN_REFERENCE_PARTICLE_TO_DRUM_RATIO",
    "MELLMANN_FROUDE_BANDS",
    "REGIMES",
    "REGIME_CODES",
    "RegimeResult",
    "centrifuging_froude",
    "classify_regime",
    "classify_regime_grid",
    "critical_wall_friction",
    "henein_shift",
    "regime_boundaries",
    "regime_names",
    "single_grain_centrifuging_froude",
    "slipping_froude_limit",
]
