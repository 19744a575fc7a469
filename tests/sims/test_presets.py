"""The paper-regime presets (config/strings, config/ksz, config/paper_regime.yaml) load,
and give the paper's kurtosis of each sky alone: calibration, measured, with its scatter.

Issue 31: our physical skies are ~30× less kurtotic than the paper's (strings: the
central-limit law of a network strung from last scattering; KSZ: the lightest clusters)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from nongauss import simulate
from nongauss.settings import settings_from_config
from nongauss.stats import excess_kurtosis
from nongauss.transforms import atrous, owt

CONFIG = Path(__file__).resolve().parents[2] / "config"
PRESETS = sorted(p.relative_to(CONFIG) for p in CONFIG.rglob("*.yaml"))


def _preset(name: str) -> dict:
    return yaml.safe_load((CONFIG / name).read_text())


@pytest.mark.parametrize("name", [str(p) for p in PRESETS])
def test_every_preset_is_a_valid_config(name):
    if name == "instruments.yaml":  # the instruments' table, not a config
        return
    settings_from_config(_preset(name))


def test_the_paper_regime_is_the_two_paper_kurtosis_presets():
    regime = _preset("paper_regime.yaml")
    assert regime["strings"] == _preset("strings/paper_kurtosis.yaml")["strings"]
    assert regime["ksz"] == _preset("ksz/paper_kurtosis.yaml")["ksz"]


def _kurtosis(images, transform, band):
    values = [excess_kurtosis(transform(image, n_scales=1)[band].coefficients) for image in images]
    return float(np.mean(values)), float(np.std(values, ddof=1) / math.sqrt(len(values)))


@pytest.mark.slow
def test_paper_kurtosis_strings_alone_have_the_papers_owt_kurtosis():
    # Paper Table 3: OWT 1,3 K̄ = 51.4. Measured 55.6, a scatter of 15 a map (maps 0-5).
    settings = settings_from_config(_preset("strings/paper_kurtosis.yaml"))
    maps = [simulate("cs", i, settings) for i in range(6)]
    mean, error = _kurtosis(maps, owt, 2)
    assert abs(mean - 51.4) < 15 and error < 8, (mean, error)
    physical = [simulate("cs", i, settings_from_config()) for i in (0, 1)]
    assert _kurtosis(physical, owt, 2)[0] < 3  # the whole history: the central-limit law


@pytest.mark.slow
def test_paper_kurtosis_ksz_alone_has_the_papers_kurtosis_and_share(cmb_spectrum):
    # Paper Table 2: à trous band 1 K̄ = 80.4; its share of D1's first-scale variance
    # 9.5 % (Tables 2 and 4). Measured 85 (scatter 7 a map) and the share from f_gas.
    settings = settings_from_config(_preset("ksz/paper_kurtosis.yaml"))
    ksz = [simulate("ksz", i, settings) for i in range(4)]
    mean, _ = _kurtosis(ksz, atrous, 0)
    assert abs(mean - 80.4) < 25, mean
    cmb = [simulate("cmb", i, settings, spectrum=cmb_spectrum) for i in range(4)]
    variance = {
        name: np.mean([atrous(m, n_scales=1)[0].coefficients.var() for m in maps])
        for name, maps in (("ksz", ksz), ("cmb", cmb))
    }
    share = variance["ksz"] / (variance["ksz"] + variance["cmb"])
    assert abs(share - 0.095) < 0.02, share
