"""elastocap.fit_image's membrane form (scene=, measured=): a drop on a
clamped film rendered from the FE's own profile, its volume and the film's
pre-tension recovered within their standard errors; the CLI's row for the
same frame; bad combinations typed errors."""

import numpy as np
import pytest

import elastocap
from test_fit_image import backlit, untimed, write_png

# A 5 uL water drop on a PDMS film clamped on r0 = 5 mm (as the photo crate's tests)
SCENE = """kind = "sessile"
[units]
r0_m = 0.005
gamma_n_m = 0.072
rho_kg_m3 = 997
volume_ul = 5.0
pretension_n_m = 0.15
gamma_sv_n_m = 0.020
gamma_sl_n_m = 0.0446
[membrane]
material = "i2"
[mesh]
elements = 400
"""

MEASURED = """
[[experiment]]
volume_ul = 4.4
pretension_n_m = 0.19

[free]
"drop.volume_ul" = []
"membrane.pretension_n_m" = []
"""

PX_PER_MM, R0_MM = 110.0, 5.0


def fill(polys, w, h, ss=8):
    """Coverage of the union of polygons (px, x right, y down) on a w x h
    frame, pixel centres on integers: exact across each of ss sub-rows."""
    cols = np.arange(w)
    cov = np.zeros((h * ss, w))
    edges = []
    for poly in polys:
        p = np.asarray(poly, float)
        edges.append((p, np.roll(p, -1, axis=0)))
    for i, y in enumerate((np.arange(h * ss) + 0.5) / ss - 0.5):
        spans = []
        for p, q in edges:
            m = (p[:, 1] <= y) != (q[:, 1] <= y)
            if m.any():
                x = np.sort(p[m, 0] + (y - p[m, 1]) * (q[m, 0] - p[m, 0]) / (q[m, 1] - p[m, 1]))
                spans += list(zip(x[0::2], x[1::2]))
        merged = []
        for a, b in sorted(spans):
            if merged and a <= merged[-1][1]:
                merged[-1][1] = max(merged[-1][1], b)
            else:
                merged.append([a, b])
        for a, b in merged:
            cov[i] += np.clip(np.minimum(cols + 0.5, b) - np.maximum(cols - 0.5, a), 0.0, 1.0)
    return cov.reshape(h, ss, w).mean(axis=1)


def render(profile, origin=(380.37, 230.61), size=(760, 420), half_px=3.0, seed=7):
    """The side view of a drop on a film: the drop's silhouette and the
    film a band of half-thickness `half_px` around its envelopes (its
    highest and lowest points outward of each radius), dark on a bright
    background, blurred 1.5 px, 1% noise."""
    s = PX_PER_MM * R0_MM  # px per r0
    part, r, z = profile["part"], profile["r"], profile["z"]
    drop = np.c_[r[part == "drop"], z[part == "drop"]]
    wet = np.c_[r[part == "wet"], z[part == "wet"]]
    dry = np.c_[r[part == "dry"], z[part == "dry"]]

    def px(x, zz):
        return (origin[0] + x * s, origin[1] - zz * s)

    body = [px(-x, zz) for x, zz in drop[::-1]] + [px(x, zz) for x, zz in drop[1:]]
    body += [px(x, zz) for x, zz in wet[::-1][1:]] + [px(-x, zz) for x, zz in wet[1:-1]]
    m = np.r_[wet, dry[1:]]
    top = np.maximum.accumulate(m[::-1, 1])[::-1]
    bottom = np.minimum.accumulate(m[::-1, 1])[::-1]
    reach = min((max(origin[0], size[0] - origin[0]) + 60.0) / s, 1.0)
    idx = np.nonzero(m[:, 0] <= reach)[0]
    hz = half_px / s
    band = [px(-m[i, 0], top[i] + hz) for i in idx[::-1]] + [px(m[i, 0], top[i] + hz) for i in idx[1:]]
    band += [px(m[i, 0], bottom[i] - hz) for i in idx[::-1]]
    band += [px(-m[i, 0], bottom[i] - hz) for i in idx[1:]]
    return backlit(fill([body, band], *size), seed)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("membrane")
    (d / "membrane.toml").write_text(SCENE)
    (d / "free.toml").write_text(MEASURED)
    truth = elastocap.solve(elastocap.Scene.from_toml(SCENE))
    frame = render(truth.profile())
    return d, frame, write_png(d / "membrane.png", frame)


def test_the_membrane_form_recovers_volume_and_pretension(cli, files):
    d, frame, png = files
    r = elastocap.fit_image(frame, scene=d / "membrane.toml", measured=d / "free.toml", px_per_mm=PX_PER_MM)
    assert r["status"] == "converged", r["message"]
    assert r["kind"] == "membrane"
    for key, truth, rel in [("drop.volume", 5.0, 0.01), ("membrane.pretension", 0.15, 0.05)]:
        si = r["parameters"][key]["si"]
        assert 0.0 < si["std_error"] < rel * truth, (key, si)
        assert abs(si["value"] - truth) < 3.0 * si["std_error"], (key, si)
    assert r["residual_rms_px"] < 0.2
    drop = r.outline()
    assert drop.ndim == 2 and drop.shape[1] == 2 and len(drop) > 50
    # the CLI's row of the same frame, its file
    code, out, err = cli(
        "fit-image", png, "--scene", d / "membrane.toml", "--measured", d / "free.toml",
        "--px-per-mm", str(PX_PER_MM), "--json",
    )
    assert code == 0, err
    from_file = elastocap.fit_image(png, scene=d / "membrane.toml", measured=d / "free.toml", px_per_mm=PX_PER_MM)
    assert untimed(dict(from_file)) == untimed(out[0])


def test_the_membrane_form_s_bad_combinations_are_typed_errors(files):
    d, frame, _ = files
    with pytest.raises(elastocap.SettingsError) as e:
        elastocap.fit_image(frame, scene=d / "membrane.toml", px_per_mm=PX_PER_MM)
    assert e.value.field == "measured"
    with pytest.raises(elastocap.SettingsError) as e:
        elastocap.fit_image(
            frame, scene=d / "membrane.toml", measured=d / "free.toml", px_per_mm=PX_PER_MM, density=1000.0
        )
    assert e.value.field == "density"
    with pytest.raises(elastocap.SettingsError) as e:
        elastocap.fit_image(frame, scene=d / "membrane.toml", measured=d / "free.toml")
    assert e.value.field == "px_per_mm"
    with pytest.raises(elastocap.SceneError, match="--scene"):
        elastocap.fit_image(frame, scene=d / "nope.toml", measured=d / "free.toml", px_per_mm=PX_PER_MM)
