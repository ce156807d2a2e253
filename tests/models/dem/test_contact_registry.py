"""The contact-law registry (drumflow.case.contact_registry): every row names a module that follows its
family's protocol, the codes are unique, the schema's names come from it, and the parameter vector is
filled in full by the sub-models' ``pack``."""

from __future__ import annotations

import importlib
import subprocess
import sys
import typing

import numpy as np
import pytest

from drumflow.case.contact_registry import DAMPING, DAMPING_SETTINGS, FAMILIES, NORMAL, ROLLING, TANGENTIAL, normal_law_names
from drumflow.case.dem import DemSettings
from drumflow.models.dem.contact.layout import N_PARAMS
from drumflow.models.dem.contact.parameters import normal_code, pack_parameters, rolling_code, tangential_code

PROTOCOL = {"normal": ("force", "elastic_energy"), "damping": ("normal_force", "tangential_coefficient"),
            "tangential": ("force",), "rolling": ("torque",)}


@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_every_row_names_a_module_with_its_family_protocol(family):
    for name, row in FAMILIES[family].items():
        module = importlib.import_module(row.module)
        assert module.__doc__ and module.__doc__.startswith(name.split("_latching")[0]), f"{name}: its docstring"
        for attr in PROTOCOL[family] + ("pack", "PARAMETERS"):
            assert hasattr(module, attr), f"{family} {name}: {attr}"
        assert set(module.PARAMETERS) <= set(range(N_PARAMS))


@pytest.mark.parametrize("family", [NORMAL, TANGENTIAL, ROLLING])
def test_law_codes_are_unique(family):
    codes = [row.code for row in family.values()]
    assert len(set(codes)) == len(codes) and min(codes) >= 0


def test_every_normal_law_names_a_damping_form():
    assert {row.damping for row in NORMAL.values()} <= set(DAMPING)


def test_schema_names_come_from_the_registry():
    fields = DemSettings.model_fields
    assert typing.get_args(fields["normal_law"].annotation) == normal_law_names() == ("hertz", "linear")
    assert typing.get_args(fields["tangential_law"].annotation) == tuple(TANGENTIAL)
    assert typing.get_args(fields["rolling_law"].annotation) == tuple(ROLLING)
    assert typing.get_args(fields["damping"].annotation) == tuple(DAMPING_SETTINGS)


def test_codes_of_the_settings():
    assert normal_code("hertz", False) == 0
    assert normal_code("linear", False) == 1
    assert normal_code("linear", True) == 2
    assert [tangential_code(n) for n in ("mindlin", "linear_history", "none")] == [0, 1, 2]
    assert [rolling_code(n) for n in ("cdt", "none")] == [0, 1]
    with pytest.raises(ValueError, match="normal_law 'jkr'"):
        normal_code("jkr", False)
    with pytest.raises(ValueError, match="rolling_law 'sds'"):
        rolling_code("sds")


def test_the_sub_models_fill_every_parameter_slot():
    filled = set()
    for family in FAMILIES.values():
        for row in family.values():
            filled |= set(importlib.import_module(row.module).PARAMETERS)
    assert filled == set(range(N_PARAMS))
    p = pack_parameters(youngs_modulus_pa=5e6, poisson_ratio=0.3, restitution=0.9, friction=0.5,
                        rolling_friction=0.1, linear_stiffness_n_m=100.0)
    assert np.all(p > 0.0)


def test_reading_a_case_loads_no_numba():
    code = "import sys, drumflow.case, drumflow.case.dem; assert 'numba' not in sys.modules, 'numba'"
    subprocess.run([sys.executable, "-c", code], check=True)
