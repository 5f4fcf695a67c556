"""elastocap.fit_image: the CLI's fit-image, so its --json objects, from
paths and numpy arrays; typed errors."""

import math
import pickle
import struct
import zlib

import numpy as np
import pytest

import elastocap

RHO, G, AIR = 1000.0, 9.80665, 1.2


def pendant_profile(beta, rn, h=2e-3):
    """The pendant Young-Laplace meridian (units of the apex radius), z up
    from the apex, until it comes back to the needle radius rn past its
    equator: (z, x) arrays, z increasing."""
    y = np.array([0.0, 0.0, 0.0])  # x, z, phi

    def f(y):
        x, z, p = y
        q = 1.0 if x < 1e-12 else math.sin(p) / x
        return np.array([math.cos(p), math.sin(p), 2.0 - beta * z - q])

    zs, xs = [0.0], [0.0]
    while True:
        k1 = f(y)
        k2 = f(y + 0.5 * h * k1)
        k3 = f(y + 0.5 * h * k2)
        k4 = f(y + h * k3)
        y = y + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        zs.append(y[1])
        xs.append(y[0])
        if y[2] > math.pi / 2 and y[0] <= rn:
            break
    return np.array(zs), np.array(xs)


def render(beta=0.3, rn=0.6, b=150.0, apex=(320.3, 600.6), size=(640, 720), seed=1):
    """A backlit pendant drop on a needle (1 mm = 2 rn b px): 8-bit grey,
    exact coverage across each of 4 sub-rows, Gaussian blur 1.5 px, 1% noise."""
    w, hgt = size
    zs, xs = pendant_profile(beta, rn)
    sub = (np.arange(hgt * 4) + 0.5) / 4.0 - 0.5  # sub-row centres, px
    z = (apex[1] - sub) / b
    half = np.where(z < 0.0, 0.0, np.where(z > zs[-1], rn, np.interp(z, zs, xs))) * b
    cols = np.arange(w)[None, :]
    lo, hi = apex[0] - half[:, None], apex[0] + half[:, None]
    cov = np.clip(np.minimum(cols + 0.5, hi) - np.maximum(cols - 0.5, lo), 0.0, 1.0)
    return backlit(cov.reshape(hgt, 4, w).mean(axis=1), seed)


def backlit(cov, seed):
    """A backlit frame of coverage `cov` (dark where covered): 8-bit grey,
    Gaussian blur 1.5 px, 1% noise."""
    img = 0.92 - 0.8 * cov
    k = np.arange(-6, 7)
    g = np.exp(-0.5 * (k / 1.5) ** 2)
    g /= g.sum()
    img = np.apply_along_axis(lambda r: np.convolve(r, g, mode="same"), 1, np.pad(img, 6, mode="edge"))
    img = np.apply_along_axis(lambda c: np.convolve(c, g, mode="same"), 0, img)[6:-6, 6:-6]
    img += np.random.default_rng(seed).normal(0.0, 0.01, img.shape)
    return np.clip(np.round(img * 255.0), 0, 255).astype(np.uint8)


def gamma_true(beta=0.3, rn=0.6, b=150.0):
    b_m = b / (2 * rn * b) * 1e-3
    return (RHO - AIR) * G * b_m**2 / beta * 1e3


def write_png(path, a):
    """An 8-bit grey PNG (no imaging library needed)."""
    h, w = a.shape
    raw = b"".join(b"\x00" + a[j].tobytes() for j in range(h))

    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")
    path.write_bytes(png)
    return path


def untimed(r):
    return {k: v for k, v in r.items() if k not in ("fit_ms", "frame_ms")}


@pytest.fixture(scope="module")
def frame():
    return render()


def test_fit_image_equals_the_cli_and_finds_the_surface_tension(cli, tmp_path, frame):
    path = write_png(tmp_path / "drop.png", frame)
    r = elastocap.fit_image(path, needle_diameter_mm=1.0, density=RHO)
    code, out, err = cli("fit-image", path, "--needle-diameter-mm", "1.0", "--density", RHO, "--json")
    assert code == 0, err
    assert isinstance(r, dict) and r["status"] == "converged" and r["kind"] == "pendant"
    assert untimed(r) == untimed(out[0])
    g = r["surface_tension_mn_m"]
    assert abs(g["value"] - gamma_true()) / gamma_true() < 2e-3, (g, gamma_true())
    assert 0 < g["std_error"] < 0.01 * g["value"]
    # the fitted outline: on the drop's edge, from the needle over the apex
    o = r.outline()
    assert o.ndim == 2 and o.shape[1] == 2 and o.shape[0] > 500
    assert abs(o[:, 1].max() - 600.6) < 0.5  # the apex row
    assert abs(o[:, 0].mean() - 320.3) < 1.0
    # a dict: pickles with its outline
    back = pickle.loads(pickle.dumps(r))
    assert back == r and np.array_equal(back.outline(), o)


def test_arrays_and_lists_give_the_files_numbers(tmp_path, frame):
    path = write_png(tmp_path / "drop.png", frame)
    from_file = elastocap.fit_image(str(path), needle_diameter_mm=1.0, density=RHO)
    from_u8 = elastocap.fit_image(frame, needle_diameter_mm=1.0, density=RHO)
    from_float = elastocap.fit_image(frame / 255.0, needle_diameter_mm=1.0, density=RHO)
    from_rgb = elastocap.fit_image(np.repeat(frame[..., None], 3, axis=2), needle_diameter_mm=1.0, density=RHO)
    assert from_u8["image"] == "array"
    # a grey integer array is decoded as the file is: the same bits
    a, b = untimed(from_u8), untimed(from_file)
    a.pop("image"), b.pop("image")
    assert a == b
    # float and colour arrays round differently in a grey level's last bit
    for r in (from_float, from_rgb):
        g, h = r["surface_tension_mn_m"], from_file["surface_tension_mn_m"]
        assert r["status"] == "converged" and abs(g["value"] - h["value"]) < 0.05 * h["std_error"]
    rows = elastocap.fit_image([path, frame], needle_diameter_mm=1.0, density=RHO, interval_s=0.5)
    assert isinstance(rows, list) and [r["frame"] for r in rows] == [0, 1]
    assert rows[1]["image"] == "array[1]" and rows[1]["time_s"] == 0.5
    # the warm-started second frame is its cold fit (the polish)
    assert rows[1]["surface_tension_mn_m"] == from_u8["surface_tension_mn_m"]
    # on one thread or several: the same rows, in frame order
    many = [path, frame, frame / 255.0, path, frame, path]
    one = elastocap.fit_image(many, needle_diameter_mm=1.0, density=RHO, threads=1)
    two = elastocap.fit_image(many, needle_diameter_mm=1.0, density=RHO, threads=2)
    assert [r["frame"] for r in two] == list(range(6))
    # a chunk's first frame starts cold: only its iteration count may differ
    strip = lambda r: {k: v for k, v in untimed(r).items() if k != "iterations"}  # noqa: E731
    assert [strip(r) for r in one] == [strip(r) for r in two]
    assert all(np.array_equal(a.outline(), b.outline()) for a, b in zip(one, two))


def test_bad_images_and_settings_are_typed_errors(tmp_path, frame):
    missing = tmp_path / "missing.png"
    with pytest.raises(elastocap.ImageError) as e:
        elastocap.fit_image(missing, needle_diameter_mm=1.0)
    assert e.value.image == str(missing) and "no such file" in str(e.value)
    corrupt = tmp_path / "corrupt.png"
    corrupt.write_bytes(b"\x89PNG\r\n\x1a\n garbage")
    with pytest.raises(elastocap.ImageError):
        elastocap.fit_image(corrupt)
    # in a list: a failed row, the batch goes on
    rows = elastocap.fit_image([corrupt, frame], needle_diameter_mm=1.0, density=RHO)
    assert rows[0]["status"] == "failed" and "corrupt.png" in rows[0]["message"]
    assert rows[0].outline() is None and rows[1]["status"] == "converged"
    with pytest.raises(elastocap.ImageError):
        elastocap.fit_image([np.zeros((4, 4, 2, 1))])
    with pytest.raises(elastocap.ImageError):
        elastocap.fit_image(frame * 2.0)
    with pytest.raises(elastocap.ImageError, match="no drop|no needle|drop"):
        elastocap.fit_image(np.full((100, 100), 200, np.uint8))
    with pytest.raises(elastocap.SettingsError) as e:
        elastocap.fit_image(frame, needle_diameter_mm=1.0, density=-5.0)
    assert e.value.field == "density"
    with pytest.raises(elastocap.SettingsError):
        elastocap.fit_image(frame, roi="1,2,3")
    with pytest.raises(elastocap.SettingsError) as e:
        elastocap.fit_image(frame, needle_diameter_mm=1.0, density=RHO, threads=0)
    assert e.value.field == "threads"
    with pytest.raises(TypeError):
        elastocap.fit_image(5)
