"""Reference tables generated from the code, so the docs cannot drift from it.

``case_reference_markdown()`` renders the case schema (:mod:`drumflow.case`) as Markdown: one table
per section with each key, its type, its default and what is allowed. The README's case-file
reference is this text (a test checks that it is current; ``drumflow case-reference`` prints it).
"""

from __future__ import annotations

import typing

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from drumflow.case import schema
from drumflow.case.continuum import ContinuumNumerics, ContinuumSettings
from drumflow.case.dem import DemSettings, Lifters, SizeDistribution
from drumflow.case.materials import FLUIDS, MATERIALS

_SECTIONS: list[tuple[str, type[BaseModel]]] = [
    ("drum", schema.Drum),
    ("material", schema.MaterialSection),
    ("fluid", schema.FluidSection),
    ("mixture", schema.MixtureSection),
    ("mixture.species", schema.SpeciesSection),
    ("operation", schema.Operation),
    ("model", schema.ModelSection),
    ("model.analytic", schema.AnalyticSettings),
    ("model.analytic.sections", schema.LayerSectionInput),
    ("model.continuum", ContinuumSettings),
    ("model.continuum.numerics", ContinuumNumerics),
    ("model.dem", DemSettings),
    ("model.dem.size_distribution", SizeDistribution),
    ("model.dem.lifters", Lifters),
    ("output", schema.Output),
]

_BOUND_WORDS = {"gt": ">", "ge": ">=", "lt": "<", "le": "<="}


def _type_name(annotation: typing.Any) -> str:
    origin = typing.get_origin(annotation)
    if origin is typing.Literal:
        return " \\| ".join(f'`"{a}"`' for a in typing.get_args(annotation))
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        return " or ".join(_type_name(a) for a in args) + " (optional)"
    if origin is list:
        (inner,) = typing.get_args(annotation)
        return f"list of {_type_name(inner)}"
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return "table"
    return getattr(annotation, "__name__", str(annotation))


def _bounds(field) -> str:
    parts = []
    for meta in field.metadata:
        for attr, word in _BOUND_WORDS.items():
            value = getattr(meta, attr, None)
            if value is not None:
                parts.append(f"{word} {value:.6g}" if isinstance(value, float) else f"{word} {value}")
    return ", ".join(parts)


def _default(section: str, name: str, field) -> str:
    if section in ("material", "mixture.species") and name not in ("name", "volume_fraction"):
        return "library"
    if section == "fluid" and name != "name":
        return "library"
    if field.default_factory is not None:
        return "(table)"
    if field.default is PydanticUndefined:
        return "required"
    if field.default is None:
        return "absent"
    value = field.default
    return f"`{value!r}`" if not isinstance(value, str) else f'`"{value}"`'


def case_reference_markdown() -> str:
    """The case-file reference as Markdown."""
    lines = [
        "SI units; angles in degrees and speed in rpm where typed. Unknown keys are errors. "
        "`library` means the value of the named library material or fluid "
        f"(materials: {', '.join(f'`{m}`' for m in MATERIALS)}; fluids: {', '.join(f'`{f}`' for f in FLUIDS)}); "
        "`absent` means an optional input that the model estimates when it is not given.",
        "",
    ]
    for section, model in _SECTIONS:
        heading = f"[[{section}]]" if section.endswith("sections") else f"[{section}]"
        summary = " ".join((model.__doc__ or "").strip().split("\n\n")[0].split())
        lines += [f"#### `{heading}`", "", summary.replace(":mod:", ""), ""]
        lines += ["| key | type | default | allowed | meaning |", "|---|---|---|---|---|"]
        for name, field in model.model_fields.items():
            if _type_name(field.annotation) == "table":
                continue
            lines.append(
                f"| `{name}` | {_type_name(field.annotation)} | {_default(section, name, field)} | "
                f"{_bounds(field)} | {(field.description or '').replace('|', '/')} |"
            )
        lines.append("")
    lines += ["#### Library materials", "", "| name | d [mm] | rho_s [kg/m3] | packing | mu_s | mu_d | e | source |",
              "|---|---|---|---|---|---|---|---|"]
    for m in MATERIALS.values():
        lines.append(
            f"| `{m.name}` | {m.particle_diameter_m * 1e3:g} | {m.particle_density_kg_m3:g} | {m.packing_fraction:g} | "
            f"{m.mu_s:g} | {m.mu_d:g} | {m.restitution_coefficient:g} | {m.notes} |"
        )
    lines += ["", "| fluid | rho_f [kg/m3] | viscosity [Pa s] | source |", "|---|---|---|---|"]
    for f in FLUIDS.values():
        lines.append(f"| `{f.name}` | {f.density_kg_m3:g} | {f.viscosity_pa_s:g} | {f.notes} |")
    lines.append("")
    return "\n".join(lines)


README_START = "<!-- case-reference:start (generated by `python -m drumflow.case.reference README.md`; do not edit) -->"
README_END = "<!-- case-reference:end -->"


def readme_with_reference(readme_text: str) -> str:
    """``readme_text`` with the text between the case-reference markers replaced by the current
    reference."""
    head, start, rest = readme_text.partition(README_START)
    _, end, tail = rest.partition(README_END)
    if not start or not end:
        raise ValueError("README has no case-reference markers")
    return f"{head}{README_START}\n{case_reference_markdown()}{README_END}{tail}"


if __name__ == "__main__":  # python -m drumflow.case.reference README.md
    import sys
    from pathlib import Path

    for name in sys.argv[1:]:
        path = Path(name)
        path.write_text(readme_with_reference(path.read_text(encoding="utf-8")), encoding="utf-8")
        print(f"updated {path}")
