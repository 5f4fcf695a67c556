"""shoot, verify and family: the CLI's functions, so the CLI's JSON."""

import numpy as np
import pytest

import elastocap
from conftest import HARD, SCENES, without_timing


def test_shoot_equals_the_cli(cli):
    path = SCENES / "pendent.toml"
    r = elastocap.shoot(path)
    code, out, _ = cli("shoot", path, "--json")
    assert code == 0 and r.method == "shooting"
    assert without_timing(r.to_dict()) == without_timing(out)
    assert r.elements is None and r.errors["theta_d_deg"] > 0


def test_shoot_no_equilibrium_has_the_fe_reason():
    with pytest.raises(elastocap.NoEquilibrium) as e:
        elastocap.shoot(HARD / "neumann-edge-open.toml")
    assert e.value.reason == "neumann_open" and e.value.method == "shooting"
    assert e.value.result is None


def test_verify_equals_the_cli(cli):
    path = SCENES / "default.toml"
    v = elastocap.verify(path)
    code, out, _ = cli("verify", path, "--json")
    assert code == 0 and v.all_pass
    assert without_timing(v.to_dict()) == without_timing(out)
    assert len(v.comparison) == 12 and all(r["pass"] for r in v.comparison)
    assert v.fe.theta_d_deg == out["fe"]["theta_d_deg"] and v.shooting.method == "shooting"


def test_verify_without_equilibrium_gives_both_reasons(cli):
    path = HARD / "neumann-edge-open.toml"
    v = elastocap.verify(path)
    code, out, _ = cli("verify", path, "--json")
    assert code == 1 and not v.all_pass and v.same_reason
    assert v.to_dict() == out and v.shooting is None and v.comparison == []
    assert v.fe.status == "no equilibrium"


def test_family_equals_the_cli(cli):
    path = SCENES / "default.toml"
    t = elastocap.family(path, 0.3, 0.4, 3)
    code, out, _ = cli("family", path, "--contact-reference", "0.3:0.4:3", "--json")
    assert code == 0 and t.to_dict() == out
    assert t["contact_reference"].dtype == np.float64 and len(t) == 3
    assert (t["status"] == "converged").all()
    # the energy is lowest where the stretch jump is smallest (5.12)
    assert np.argmin(t["energy"]) == np.argmin(t["stretch_jump"])
    with pytest.raises(elastocap.SettingsError):
        elastocap.family(path, 0.4, 0.3, 3)
