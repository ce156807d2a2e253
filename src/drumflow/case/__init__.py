"""The case: what a user describes (drum, material, fluid, operation, model, output), validated.

``schema`` holds the pydantic sections and the loaders, ``materials`` the sources' library of
materials and fluids, ``continuum`` and ``dem`` the settings of those models, ``reference`` the
case-file reference generated from the schema.
"""

from drumflow.case.schema import (  # noqa: F401
    DEFAULT_CASE,
    Case,
    CaseError,
    build_case,
    case_error_from,
    default_case,
    load_case,
    load_case_text,
    read_toml,
)
