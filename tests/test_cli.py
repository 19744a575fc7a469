"""The command line on users' maps: results, formats, and bad input refused (issue 8)."""

from __future__ import annotations

import h5py
import numpy as np
import pandas as pd
import pytest

from nongauss.cli import main
from nongauss.flatsky import HEALPIX_UNSEEN


@pytest.fixture(scope="module")
def string_map(tmp_path_factory) -> np.ndarray:
    from nongauss import simulate

    folder = tmp_path_factory.mktemp("maps")
    image = simulate("cs", 0, {"map": {"n_pixels": 256}})
    np.save(folder / "strings.npy", image)
    return image


def test_analyse_prints_and_writes_the_table(tmp_path, string_map, capsys):
    np.save(tmp_path / "map.npy", string_map)
    out = tmp_path / "table.csv"
    status = main(
        [
            "analyse",
            str(tmp_path / "map.npy"),
            "--twins",
            "3",
            "--transforms",
            "atrous",
            "curvelet",
            "--out",
            str(out),
        ]
    )
    assert status == 0
    table = pd.read_csv(out)
    assert set(table["transform"]) == {"atrous", "curvelet"}
    assert {
        "kurtosis",
        "skewness",
        "twin_kurtosis_mean",
        "twin_kurtosis_std",
        "normalised_kurtosis",
    } <= set(table.columns)
    finest = table[(table["transform"] == "curvelet") & (table["band"] == "1,1")].iloc[0]
    assert finest["normalised_kurtosis"] > 3  # strings: far above their own twins
    products = pd.read_csv(tmp_path / "table_products.csv")
    assert set(products["product"]) == {"atrous_x_curvelet"}
    printed = capsys.readouterr().out
    assert "normalised_kurtosis" in printed and "atrous_x_curvelet" in printed


def test_fits_and_hdf5_maps_are_read(tmp_path, string_map):
    from astropy.io import fits

    fits.PrimaryHDU(string_map.astype(np.float32)).writeto(tmp_path / "map.fits")
    with h5py.File(tmp_path / "map.h5", "w") as handle:
        handle["sky/temperature"] = string_map
    for name, extra in (("map.fits", []), ("map.h5", ["--dataset", "sky/temperature"])):
        out = tmp_path / f"{name}.h5"
        assert (
            main(
                [
                    "analyse",
                    str(tmp_path / name),
                    "--twins",
                    "0",
                    "--transforms",
                    "owt",
                    "--out",
                    str(out),
                    *extra,
                ]
            )
            == 0
        )
        with h5py.File(out) as handle:
            assert handle["bands/kurtosis"].shape == (15,)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda p: None, "does not exist"),
        (lambda p: p.write_text("not a map"), "cannot read map file"),
        (lambda p: np.save(p, np.zeros((4, 4, 4))), "must be a 2-D array"),
        (lambda p: np.save(p, np.full((300, 300), np.nan)), "NaN or infinite"),
        (lambda p: np.save(p, np.where(np.eye(300) > 0, HEALPIX_UNSEEN, 0.0)), "HEALPix UNSEEN"),
        (lambda p: np.save(p, np.zeros((300, 40))), "too small"),
        # issue 29: a pixel at 1e308 gave 24 bands of inf/NaN with no note
        (lambda p: np.save(p, np.where(np.eye(300) > 0, 1e308, 0.0)), "up to 1e+308"),
    ],
)
def test_bad_maps_are_refused_before_work(tmp_path, capsys, make, message):
    path = tmp_path / "map.npy"
    make(path)
    out = tmp_path / "out.csv"
    assert main(["analyse", str(path), "--out", str(out)]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()
    assert list(tmp_path.glob(".*tmp*")) == []


def test_unknown_transform_and_bad_options(tmp_path, string_map, capsys):
    np.save(tmp_path / "map.npy", string_map)
    assert main(["analyse", str(tmp_path / "map.npy"), "--transforms", "wavelet"]) == 2
    assert "unknown transforms ['wavelet']" in capsys.readouterr().err
    assert main(["analyse", str(tmp_path / "map.npy"), "--out", str(tmp_path / "x.txt")]) == 2
    assert "expected a .csv" in capsys.readouterr().err


def test_an_output_in_a_missing_folder_is_refused_before_work(tmp_path, string_map, capsys):
    # It used to simulate (or analyse) first and fail on the write with a traceback.
    missing = tmp_path / "no such folder"
    np.save(tmp_path / "map.npy", string_map)
    assert main(["simulate", "ksz", "--seed", "1", "--out", str(missing / "k.npy")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["analyse", str(tmp_path / "map.npy"), "--out", str(missing / "t.csv")]) == 2
    assert "does not exist" in capsys.readouterr().err
    (tmp_path / "taken.h5").mkdir()
    assert main(["simulate", "cmb", "--seed", "1", "--out", str(tmp_path / "taken.h5")]) == 2
    assert "is a folder" in capsys.readouterr().err
    assert not missing.exists()


def test_simulate_writes_one_map(tmp_path, capsys):
    config = tmp_path / "small.yaml"
    config.write_text("map:\n  n_pixels: 128\n")
    for suffix in (".npy", ".h5", ".fits"):
        out = tmp_path / f"ksz{suffix}"
        assert (
            main(["simulate", "ksz", "--seed", "4", "--out", str(out), "--config", str(config)])
            == 0
        )
        assert out.exists()
    np.testing.assert_allclose(
        np.load(tmp_path / "ksz.npy"),
        h5py.File(tmp_path / "ksz.h5")["map"][...],
        rtol=1e-6,
        atol=1e-6,
    )
    assert main(["simulate", "dust", "--seed", "1", "--out", str(tmp_path / "d.npy")]) == 2
    assert "unknown component 'dust'" in capsys.readouterr().err
    bad = tmp_path / "bad.yaml"
    bad.write_text("ksz:\n  gas_fraction: 0\n")
    assert (
        main(
            [
                "simulate",
                "ksz",
                "--seed",
                "1",
                "--out",
                str(tmp_path / "k.npy"),
                "--config",
                str(bad),
            ]
        )
        == 2
    )
    assert "ksz.gas_fraction" in capsys.readouterr().err


def test_help_explains_every_option(capsys):
    with pytest.raises(SystemExit):
        main(["analyse", "--help"])
    text = capsys.readouterr().out
    for option in ("--twins", "--transforms", "--out", "--config", "--dataset", "--seed"):
        assert option in text


def test_the_output_may_not_be_the_input(tmp_path, string_map, capsys):
    # `nongauss analyse mine.h5 --out mine.h5` used to replace the map with the table.
    import os

    from nongauss.io import write_map

    path = tmp_path / "mine.h5"
    write_map(path, string_map, {"component": "cs"})
    before = path.read_bytes()
    assert main(["analyse", str(path), "--twins", "0", "--out", str(path)]) == 2
    assert "is the input" in capsys.readouterr().err
    link = tmp_path / "link.h5"
    os.symlink(path, link)
    assert main(["analyse", str(path), "--twins", "0", "--out", str(link)]) == 2
    assert "is the input" in capsys.readouterr().err
    assert path.read_bytes() == before


def test_the_output_may_be_no_input_nor_write_over_one_through_its_companion(
    tmp_path, string_map, capsys
):
    """Issue 29: `--mask mask.h5 --out mask.h5` replaced the mask with the table, and
    `--config t_products.csv --out t.csv` the config with the products."""
    np.save(tmp_path / "map.npy", string_map)
    mask = tmp_path / "mask.h5"
    with h5py.File(mask, "w") as handle:
        handle["mask"] = np.ones(string_map.shape)
    before = mask.read_bytes()
    argv = ["analyse", str(tmp_path / "map.npy"), "--twins", "2", "--transforms", "atrous"]
    assert main([*argv, "--mask", str(mask), "--out", str(mask)]) == 2
    assert f"is the input {str(mask)!r}" in capsys.readouterr().err
    assert mask.read_bytes() == before
    config = tmp_path / "t_products.csv"
    config.write_text("map:\n  pixel_arcmin: 1.5\n")
    assert main([*argv, "--config", str(config), "--out", str(tmp_path / "t.csv")]) == 2
    err = capsys.readouterr().err
    assert f"writes {str(config)!r}, which is the input" in err
    assert config.read_text() == "map:\n  pixel_arcmin: 1.5\n"
    assert not (tmp_path / "t.csv").exists()


def test_an_output_whose_companion_is_a_folder_or_whose_name_is_too_long_is_refused_first(
    tmp_path, string_map, capsys
):
    # Both were found after all the work, as tracebacks (the old t.csv already replaced).
    np.save(tmp_path / "map.npy", string_map)
    (tmp_path / "t.csv").write_text("old")
    (tmp_path / "t_products.csv").mkdir()
    argv = ["analyse", str(tmp_path / "map.npy"), "--twins", "2", "--transforms", "atrous"]
    assert main([*argv, "--out", str(tmp_path / "t.csv")]) == 2
    assert "t_products.csv', which is a folder" in capsys.readouterr().err
    assert (tmp_path / "t.csv").read_text() == "old"
    long = tmp_path / ("x" * 246 + ".csv")  # 250 bytes: its companion would be 259
    assert main([*argv, "--out", str(long)]) == 2
    err = capsys.readouterr().err
    assert "has a name of 259 bytes: this file system takes at most 255" in err


def test_one_twin_is_refused_and_few_twins_warn_in_one_line(tmp_path, string_map, capsys):
    np.save(tmp_path / "map.npy", string_map)
    argv = ["analyse", str(tmp_path / "map.npy"), "--transforms", "atrous"]
    assert main([*argv, "--twins", "1"]) == 2  # gave NaN normalised kurtosis silently
    assert "one twin does not have" in capsys.readouterr().err
    assert main([*argv, "--twins", "5"]) == 0
    warnings = [line for line in capsys.readouterr().err.splitlines() if "warning" in line]
    assert len(warnings) == 1 and "±35 %" in warnings[0] and "--twins 20" in warnings[0]


def test_an_unwritable_or_full_output_folder_is_refused_before_work(
    tmp_path, string_map, capsys, monkeypatch
):
    # Found after the whole computation, as a traceback, before. The folder's permissions
    # are asked of the system (a test run as root may write anywhere: ask it to say no).
    import os
    import shutil

    np.save(tmp_path / "map.npy", string_map)
    locked = tmp_path / "locked"
    locked.mkdir()
    real_access = os.access
    monkeypatch.setattr(
        os, "access", lambda p, m: False if str(p) == str(locked) else real_access(p, m)
    )
    assert main(["analyse", str(tmp_path / "map.npy"), "--out", str(locked / "t.csv")]) == 2
    assert "not writable" in capsys.readouterr().err
    monkeypatch.setattr(shutil, "disk_usage", lambda p: shutil._ntuple_diskusage(10, 10, 0))
    assert main(["simulate", "cmb", "--seed", "1", "--out", str(tmp_path / "c.npy")]) == 2
    assert "MB free" in capsys.readouterr().err
    assert not (tmp_path / "c.npy").exists()


def test_a_stale_products_companion_is_removed(tmp_path, string_map, capsys):
    np.save(tmp_path / "map.npy", string_map)
    out = tmp_path / "table.csv"
    assert main(["analyse", str(tmp_path / "map.npy"), "--twins", "2", "--out", str(out)]) == 0
    companion = tmp_path / "table_products.csv"
    assert companion.exists()
    # Without twins there are no products: the old file would pass for this table's.
    assert main(["analyse", str(tmp_path / "map.npy"), "--twins", "0", "--out", str(out)]) == 0
    assert not companion.exists()
    capsys.readouterr()


def test_a_config_with_a_yaml_error_is_one_line(tmp_path, capsys):
    config = tmp_path / "bad.yaml"
    config.write_text("map:\n  n_pixels: [256\n")
    assert (
        main(
            [
                "simulate",
                "cmb",
                "--seed",
                "1",
                "--out",
                str(tmp_path / "c.npy"),
                "--config",
                str(config),
            ]
        )
        == 2
    )
    error = capsys.readouterr().err
    assert "is not valid YAML at line" in error and "Traceback" not in error
    assert len(error.strip().splitlines()) == 1


def test_a_seed_beyond_int64_is_refused_before_work(tmp_path, capsys):
    out = tmp_path / "x.h5"
    assert main(["simulate", "cmb", "--seed", str(2**70), "--out", str(out)]) == 2
    assert "--seed must be >= 0 and < 2**63" in capsys.readouterr().err
    assert not out.exists()


def test_fits_maps_are_found_past_an_empty_primary_and_past_masks(tmp_path, string_map, capsys):
    from astropy.io import fits

    mask = (np.abs(string_map) < 100).astype(np.int16)
    path = tmp_path / "sky.fits"
    fits.HDUList(
        [fits.PrimaryHDU(), fits.ImageHDU(mask, name="MASK"), fits.ImageHDU(string_map, name="T")]
    ).writeto(path)
    # The default: the first 2-D floating-point image (the map, not the mask before it).
    assert main(["analyse", str(path), "--twins", "0", "--transforms", "atrous"]) == 0
    shown = capsys.readouterr().out
    assert main(["analyse", str(path), "--hdu", "T", "--twins", "0", "--transforms", "atrous"]) == 0
    assert capsys.readouterr().out == shown
    # Only a mask: refused by default, naming it and --hdu; taken when asked for.
    only_mask = tmp_path / "mask.fits"
    fits.HDUList([fits.PrimaryHDU(), fits.ImageHDU(mask, name="MASK")]).writeto(only_mask)
    assert main(["analyse", str(only_mask), "--twins", "0"]) == 2
    error = capsys.readouterr().err
    assert "no floating-point image" in error and "--hdu" in error and "MASK" in error
    assert main(["analyse", str(only_mask), "--hdu", "9", "--twins", "0"]) == 2
    assert "has no HDU '9'" in capsys.readouterr().err


def test_progress_says_how_far_along_when_not_on_a_terminal():
    import io

    from nongauss.cli import progress

    stream = io.StringIO()  # a log file or a pipe: no terminal
    assert list(progress(range(40), 40, "twins", stream)) == list(range(40))
    lines = stream.getvalue().splitlines()
    assert len(lines) == 10 and lines[0].startswith("twins: 4/40 (10 %)")
    assert lines[-1].startswith("twins: 40/40 (100 %)")


def test_a_map_too_small_for_some_transforms_names_those_that_fit(tmp_path, capsys):
    image = np.random.default_rng(0).standard_normal((96, 96))
    np.save(tmp_path / "small.npy", image)
    assert main(["analyse", str(tmp_path / "small.npy"), "--twins", "0"]) == 2
    error = capsys.readouterr().err
    assert "owt needs 224" in error and "curvelet needs 100" in error
    assert "--transforms atrous ridgelet16 ridgelet32" in error
    command = ["analyse", str(tmp_path / "small.npy"), "--twins", "0", "--transforms"]
    assert main([*command, "atrous", "ridgelet16", "ridgelet32"]) == 0
    capsys.readouterr()


def test_simulate_cmb_caches_the_camb_spectrum_on_disk(tmp_path, monkeypatch, capsys, cmb_spectrum):
    from nongauss.sims import spectrum as spectrum_module

    monkeypatch.setenv(spectrum_module.CACHE_VARIABLE, str(tmp_path / "cache"))
    # CAMB runs in a fresh process, which writes the cache: here a stand-in that writes
    # the session's CAMB spectrum (the real child: tests/sims/test_spectrum_cache.py)
    calls = []

    def fresh_process(target, cosmology, path, fields):
        calls.append(cosmology)
        return spectrum_module.write_cache_file(
            path, {field: getattr(cmb_spectrum, field) for field in fields}
        )

    monkeypatch.setattr(spectrum_module, "compute_in_fresh_process", fresh_process)
    config = tmp_path / "small.yaml"
    config.write_text("map: {n_pixels: 64}\n")
    maps = []
    for name in ("a.npy", "b.npy"):
        args = ["simulate", "cmb", "--seed", "2", "--out", str(tmp_path / name)]
        assert main([*args, "--config", str(config)]) == 0
        maps.append(np.load(tmp_path / name))
    said = capsys.readouterr().err
    assert len(calls) == 1  # CAMB ran for the first map only
    assert "computed by CAMB and cached in" in said and "read from" in said
    np.testing.assert_array_equal(maps[0], maps[1])  # the cached C_ℓ are CAMB's, bit for bit
    (cached,) = (tmp_path / "cache").glob("cmb-spectrum-*.npz")
    cached.write_bytes(b"not a spectrum")  # a damaged cache is computed again
    assert main([*args, "--config", str(config)]) == 0
    assert len(calls) == 2
    np.testing.assert_array_equal(np.load(tmp_path / "b.npy"), maps[0])
    # issue 29: a cache "folder" that is a file said "cached in …" though nothing was
    monkeypatch.setenv(spectrum_module.CACHE_VARIABLE, str(tmp_path / "a.npy"))
    capsys.readouterr()
    assert main([*args, "--config", str(config)]) == 0
    said = capsys.readouterr().err
    assert "not cached" in said and "a.npy' is not a writable folder" in said, said
    assert "cached in" not in said


def _bad_inputs(folder):
    """(subcommand arguments, what the message must name) for every kind of bad input."""
    good = folder / "good.npy"
    np.save(good, np.random.default_rng(0).standard_normal((256, 256)))
    text = folder / "text.npy"
    text.write_text("not a map")
    broken_yaml = folder / "broken.yaml"
    broken_yaml.write_text("map: {n_pixels: [\n")
    bad_value = folder / "bad_value.yaml"
    bad_value.write_text("transforms: {owt: {n_scales: -1}}\n")
    unknown_key = folder / "unknown_key.yaml"
    unknown_key.write_text("mapp: {}\n")
    h5 = folder / "two.h5"
    with h5py.File(h5, "w") as handle:
        handle["a"] = np.zeros((256, 256))
        handle["b"] = np.zeros((256, 256))
    single = folder / "single.h5"
    with h5py.File(single, "w") as handle:
        handle["map"] = np.load(good)
    out = str(folder / "out.csv")
    analyse = ["analyse", str(good)]
    simulate = ["simulate", "ksz", "--seed", "1", "--out", str(folder / "sky.npy")]
    return [
        (["analyse", str(folder / "missing.npy")], "does not exist"),
        (["analyse", str(text)], "cannot read map file"),
        (["analyse", str(folder / "map.txt")], ".txt"),
        (["analyse", str(h5)], "dataset"),
        (["analyse", str(h5), "--dataset", "c"], "'c'"),
        ([*analyse, "--twins", "-1"], "--twins"),
        ([*analyse, "--twins", "many"], "--twins"),
        ([*analyse, "--jobs", "0"], "--jobs"),
        ([*analyse, "--transforms", "wavelet"], "wavelet"),
        ([*analyse, "--config", str(folder / "missing.yaml")], "missing.yaml"),
        ([*analyse, "--config", str(broken_yaml)], "broken.yaml"),
        ([*analyse, "--config", str(bad_value)], "n_scales"),
        ([*analyse, "--config", str(unknown_key)], "mapp"),
        ([*analyse, "--out", str(folder / "out.txt")], "out.txt"),
        ([*analyse, "--out", str(folder / "nowhere" / "out.csv")], "does not exist"),
        (["analyse", str(single), "--out", str(single)], "is the input"),
        ([*analyse, "--out", out, "--hdu", "1"], "--hdu"),
        ([*analyse, "--bogus"], "--bogus"),
        (["simulate", "dust", "--seed", "1", "--out", out], "dust"),
        (["simulate", "ksz", "--seed", "-1", "--out", str(folder / "s.npy")], "--seed"),
        (["simulate", "ksz", "--seed", str(2**70), "--out", str(folder / "s.npy")], "2**63"),
        (["simulate", "ksz", "--seed", "1", "--out", str(folder / "s.txt")], "s.txt"),
        (["simulate", "ksz", "--seed", "1"], "--out"),
        ([*simulate, "--config", str(broken_yaml)], "broken.yaml"),
        ([*simulate, "--config", str(unknown_key)], "mapp"),
        (["transform", str(good)], "transform"),
        ([], "command"),
    ]


def test_every_subcommand_refuses_every_bad_input_in_one_line(tmp_path, capsys):
    for argv, named in _bad_inputs(tmp_path):
        try:
            status = main(argv)
        except SystemExit as stop:  # argparse's own usage errors
            status = stop.code
        err = capsys.readouterr().err
        lines = err.strip().splitlines()
        assert status == 2, (argv, err)
        assert len(lines) == 1 and "error" in lines[0], (argv, err)
        assert named in lines[0], (argv, named, err)
        assert "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir() if p.suffix in {".csv", ".txt"}) == []


def test_analyse_with_a_mask_file_or_the_maps_unseen_pixels(tmp_path, capsys):
    from nongauss.masks import point_source_mask

    observed = point_source_mask((256, 256), np.random.default_rng(0), 30, (2.0, 5.0), 10)
    image = np.random.default_rng(1).standard_normal((256, 256))
    np.save(tmp_path / "mask.npy", observed.astype(np.uint8))
    np.save(tmp_path / "map.npy", image)
    np.save(tmp_path / "holes.npy", np.where(observed, image, HEALPIX_UNSEEN))
    tables = []
    for name, mask in (("map.npy", str(tmp_path / "mask.npy")), ("holes.npy", "unseen")):
        out = tmp_path / f"{name}.csv"
        argv = ["analyse", str(tmp_path / name), "--mask", mask, "--twins", "2"]
        assert main([*argv, "--transforms", "atrous", "--out", str(out)]) == 0
        assert f"{int(observed.sum())} of 65536 pixels observed" in capsys.readouterr().err
        tables.append(pd.read_csv(out))
    pd.testing.assert_frame_equal(tables[0], tables[1])
    full = main(["analyse", str(tmp_path / "map.npy"), "--twins", "0", "--transforms", "atrous"])
    assert full == 0
    # without its mask the map with holes is refused, naming them
    assert main(["analyse", str(tmp_path / "holes.npy"), "--twins", "0"]) == 2
    assert "UNSEEN" in capsys.readouterr().err
    bad = tmp_path / "bad_mask.npy"
    np.save(bad, np.full((256, 256), 0.5))
    assert main(["analyse", str(tmp_path / "map.npy"), "--mask", str(bad)]) == 2
    assert "only 0 (masked) and 1 (observed)" in capsys.readouterr().err


def test_an_hdf5_group_and_a_fifo_are_named_for_what_they_are(tmp_path, capsys):
    # issue 29: a group named "map" gave h5py's "'ellipsis'", a FIFO "does not exist"
    import os

    path = tmp_path / "grouped.h5"
    with h5py.File(path, "w") as handle:
        handle.create_group("map")["sky"] = np.zeros((300, 300))
        handle["other"] = np.zeros((300, 300))
    assert main(["analyse", str(path), "--dataset", "map", "--out", str(tmp_path / "a.csv")]) == 2
    said = capsys.readouterr().err
    assert "'map' is a group, not a dataset" in said and "map/sky" in said, said
    assert main(["analyse", str(path), "--out", str(tmp_path / "a.csv")]) == 2
    assert "give the dataset with --dataset" in capsys.readouterr().err
    fifo = tmp_path / "pipe.npy"
    os.mkfifo(fifo)
    assert main(["analyse", str(fifo), "--out", str(tmp_path / "b.csv")]) == 2
    assert "is not a regular file" in capsys.readouterr().err


def test_a_healpix_file_given_without_healpix_says_to_add_it(tmp_path, capsys):
    healpy = pytest.importorskip("healpy")
    path = tmp_path / "sky.fits"
    healpy.write_map(path, np.zeros(healpy.nside2npix(16)), dtype=np.float64)
    assert main(["analyse", str(path), "--out", str(tmp_path / "a.csv")]) == 2
    assert "holds a HEALPix map, not a 2-D image: add --healpix" in capsys.readouterr().err


def test_a_config_enabling_the_study_mask_is_noted_not_silently_ignored(
    tmp_path, string_map, capsys
):
    # issue 29: mask.enabled in --config was silently ignored by nongauss analyse
    path, config = tmp_path / "map.npy", tmp_path / "masked.yaml"
    np.save(path, string_map)
    config.write_text("mask:\n  enabled: true\n")
    args = ["analyse", str(path), "--twins", "0", "--transforms", "atrous"]
    assert main([*args, "--config", str(config), "--out", str(tmp_path / "a.csv")]) == 0
    said = capsys.readouterr().err
    assert "mask.enabled in" in said and "give its mask with --mask" in said, said
