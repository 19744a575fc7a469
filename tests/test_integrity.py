"""Every intermediate and table carries a checksum: a changed byte is refused, named."""

import numpy as np
import pandas as pd
import pytest

from nongauss import io

REMEDY = "snakemake --cores 2 --configfile config/sweep.yaml --force {path}"


def _stats_columns():
    return {
        "dataset": ["d1", "d1"],
        "alpha": [np.nan, np.nan],
        "realisation": [0, 0],
        "transform": ["owt", "owt"],
        "band": ["1,1", "1,2"],
        "kurtosis": [0.5, 0.25],
        "skewness": [0.0, 0.1],
        "n_coefficients": [100, 100],
    }


def _writers(tmp_path):
    """(path, reader) of each kind of file the study writes."""
    from nongauss.settings import settings_from_config
    from nongauss.sims.ksz import cluster_model, map_solid_angle
    from nongauss.sims.spectrum import CMBSpectrum

    files = {}
    image = np.random.default_rng(0).standard_normal((64, 64))
    io.write_map(tmp_path / "map.h5", image, {"component": "cmb"})
    files["map"] = (tmp_path / "map.h5", io.read_map)
    io.write_stats(tmp_path / "stats.h5", _stats_columns(), {"config_digest": "x"})
    files["stats"] = (tmp_path / "stats.h5", io.read_stats)
    spectrum = CMBSpectrum(np.arange(10.0), np.linspace(1, 2, 10), 2e-9, 0.9)
    io.write_spectrum(tmp_path / "cl.h5", spectrum, {"config_digest": "x"})
    files["spectrum"] = (tmp_path / "cl.h5", io.read_spectrum)
    settings = settings_from_config({"map": {"n_pixels": 64}}, check_map_size=False)
    model = cluster_model(settings.cosmology, settings.ksz, map_solid_angle(64, 1.5))
    io.write_cluster_model(tmp_path / "model.h5", model, {"config_digest": "x"})
    files["cluster model"] = (tmp_path / "model.h5", io.read_cluster_model)
    io.write_scalars(tmp_path / "scalars.h5", {"factor": 1.5, "mode": "cmb_variance"})
    files["scalars"] = (tmp_path / "scalars.h5", io.read_scalars)
    per_map = pd.DataFrame(_stats_columns()).assign(group="d1")
    summary = pd.DataFrame(
        {
            "group": ["d1", "d1"],
            "transform": ["owt", "owt"],
            "band": ["1,1", "1,2"],
            "kurtosis_mean": [0.5, 0.25],
            "kurtosis_std": [0.1, 0.1],
            "skewness_mean": [0.0, 0.1],
            "skewness_std": [0.0, 0.0],
            "n_realisations": [1, 1],
            "normalised_kurtosis": [0.5, 0.1],
            "normalised_kurtosis_error": [0.1, 0.1],
        }
    )
    io.write_kurtosis_table(tmp_path / "kurtosis.h5", summary, per_map, {"config_digest": "x"})
    files["kurtosis table"] = (tmp_path / "kurtosis.h5", io.read_kurtosis_table)
    products = pd.DataFrame(
        {
            "group": ["d1"],
            "product": ["atrous_x_curvelet"],
            "band_a": ["1"],
            "band_b": ["1,1"],
            "value": [2.0],
            "error": [0.5],
        }
    )
    io.write_products_table(tmp_path / "products.h5", products, {"config_digest": "x"})
    files["products table"] = (tmp_path / "products.h5", io.read_products_table)
    io.write_frames(tmp_path / "frames.h5", {"curves/d2": products}, {"alphas": ["0.82"]})
    files["frames"] = (tmp_path / "frames.h5", io.read_frames)
    return files


KINDS = [
    "map",
    "stats",
    "spectrum",
    "cluster model",
    "scalars",
    "kurtosis table",
    "products table",
    "frames",
]


@pytest.mark.parametrize("kind", KINDS)
def test_a_changed_value_is_refused_with_the_file_name(tmp_path, kind):
    import h5py

    path, read = _writers(tmp_path)[kind]
    read(path)  # intact: read back
    with h5py.File(path, "r+") as handle:  # one number changed, behind the writer's back
        names = []
        handle.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
        numeric = [
            n
            for n in names
            if handle[n].dtype.kind in "fi" and np.isfinite(handle[n][()]).all()  # NaN + 0.5 = NaN
        ]
        if numeric:
            data = handle[numeric[0]]
            values = data[()]
            data[...] = values + (1 if values.dtype.kind == "i" else 0.5)
        else:  # only attributes (scalars, the kurtosis table's summaries)
            node = handle
            key = next(k for k in node.attrs if k != "content_sha256")
            node.attrs[key] = "changed"
    with pytest.raises(io.CorruptFileError, match=f"{path.name}.*(corrupt|cannot read)"):
        read(path)


@pytest.mark.parametrize("kind", ["kurtosis table", "stats"])
def test_a_changed_summary_attribute_is_refused(tmp_path, kind):
    # 𝒦 of d1/owt/1,1 went from 0.5 to 6409 with exit status 0.
    import h5py

    path, read = _writers(tmp_path)[kind]
    with h5py.File(path, "r+") as handle:
        if kind == "kurtosis table":
            handle["d1/owt/1,1"].attrs["normalised_kurtosis"] = 6409.0
        else:
            handle.attrs["config_digest"] = "y"
    with pytest.raises(io.CorruptFileError, match="corrupt: its content does not match"):
        read(path)


def test_random_bytes_in_a_maps_compressed_chunk_name_the_file(tmp_path):
    path, read = _writers(tmp_path)["map"]
    raw = bytearray(path.read_bytes())
    middle = len(raw) // 2
    raw[middle : middle + 64] = bytes(64)  # zeros over part of the compressed chunk
    path.write_bytes(bytes(raw))
    with pytest.raises(io.CorruptFileError, match="map.h5"):
        read(path, remedy=REMEDY.format(path=path))


def test_the_remedy_names_the_studys_config_files(tmp_path):
    path, read = _writers(tmp_path)["stats"]
    path.write_bytes(path.read_bytes()[:300])
    with pytest.raises(io.CorruptFileError, match="--configfile config/sweep.yaml --force"):
        read(path, remedy=REMEDY.format(path=path))


def test_a_map_copied_over_another_is_refused_by_its_identity(tmp_path):
    """A valid checksum does not make a file the one its path stands for (issue 29:
    cmb/0000.h5 copied over cmb/0001.h5 rebuilt D1-D3 of realisation 1 from CMB 0)."""
    from nongauss.study import map_identity

    image = np.random.default_rng(0).standard_normal((64, 64))
    path = tmp_path / "0001.h5"
    io.write_map(path, image, map_identity("cmb", 0, 12345, "abc"))
    io.read_map(path, None, map_identity("cmb", 0, 12345, "abc"))  # its own identity reads
    for wrong in (
        map_identity("cmb", 1, 12345, "abc"),  # another realisation
        map_identity("ksz", 0, 12345, "abc"),  # another component
        map_identity("cmb", 0, 12345, "ffffffffffffffff"),  # another config
    ):
        with pytest.raises(io.CorruptFileError, match=r"0001\.h5.*regenerate it with: redo"):
            io.read_map(path, "redo", wrong)


def test_a_stats_file_of_another_map_or_config_is_refused_named(tmp_path):
    from nongauss.study import stats_identity

    columns = _stats_columns()
    path = tmp_path / "0001.h5"
    io.write_stats(path, columns, {"config_digest": "ffffffffffffffff"})  # a valid checksum
    right = stats_identity("d1", 0, None, "ffffffffffffffff", with_twin=False)
    io.read_all_stats([path], None, [right])
    cases = {
        "config_digest": stats_identity("d1", 0, None, "0123456789abcdef", with_twin=False),
        "realisation": stats_identity("d1", 1, None, "ffffffffffffffff", with_twin=False),
        "dataset": stats_identity("d2", 0, None, "ffffffffffffffff", with_twin=False),
        "alpha": stats_identity("d1", 0, 0.82, "ffffffffffffffff", with_twin=False),
    }
    for key, identity in cases.items():
        with pytest.raises(io.CorruptFileError, match=rf"0001\.h5.* holds {key} .*redo .*0001"):
            io.read_all_stats([path], "redo {path}", [identity])
