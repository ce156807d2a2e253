"""The steady-state settings every stepping model has (one definition: :mod:`drumflow.run.steady`).

A run is steady when, over the last ``steady_window_s``, the mid-chord surface angle changed by at
most ``steady_angle_tol_deg`` and the kinetic energy of the charge by at most ``steady_ke_tol`` of
its mean, both monitors first averaged over a trailing ``steady_smoothing_s``; with
``stop_at_steady`` it ends ``steady_settle_s`` later. The fields are the same for every model;
their defaults differ where a model's monitors are noisier: the surface of a DEM charge of a few
thousand particles fluctuates by about a degree from snapshot to snapshot and a rolling DEM bed
breathes by about +-1 deg and +-20 % in kinetic energy (the DEM's defaults are about twice that);
a continuum field's monitors do not (no smoothing there).
"""

from __future__ import annotations

from pydantic import BaseModel, Field


def steady_state_settings(window_s: float, angle_tol_deg: float, ke_tol: float, settle_s: float,
                          smoothing_s: float = 0.0) -> type[BaseModel]:
    """A pydantic base class holding the steady-state fields with these defaults."""

    class SteadyStateSettings(BaseModel):
        steady_window_s: float = Field(
            window_s, gt=0, le=1e4, description="steady state: window over which angle and kinetic energy must settle [s]")
        steady_angle_tol_deg: float = Field(
            angle_tol_deg, gt=0, le=45, description="steady state: largest change of the surface angle over the window [deg]")
        steady_ke_tol: float = Field(
            ke_tol, gt=0, lt=1, description="steady state: largest relative change of the kinetic energy over the window")
        steady_smoothing_s: float = Field(
            smoothing_s, ge=0, le=1e4, description="steady state: the monitors are first averaged over this trailing "
            "span [s] (0 = not averaged)")
        stop_at_steady: bool = Field(False, description="stop once steady, after steady_settle_s more")
        steady_settle_s: float = Field(
            settle_s, ge=0, le=1e4, description="with stop_at_steady: simulated time run on after steady state is "
            "detected [s]")

    return SteadyStateSettings
