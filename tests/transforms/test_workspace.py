"""Work arrays kept between calls: reused by name, one set per thread, never shared."""

from concurrent.futures import ThreadPoolExecutor

import numpy as np

from nongauss import analyse_map
from nongauss.transforms import curvelet, ridgelet
from nongauss.transforms.workspace import Workspace, thread_workspace


def test_a_name_is_one_buffer_grown_to_the_largest_request():
    workspace = Workspace()
    small = workspace.array("a", (4, 5), np.float32)
    again = workspace.array("a", (2, 10), np.float32)
    assert np.shares_memory(small, again) and again.shape == (2, 10)
    other = workspace.array("b", (4, 5), np.float32)
    assert not np.shares_memory(small, other)
    larger = workspace.array("a", (100,), np.float32)
    assert larger.size == 100 and workspace.array("a", (3,), np.float32).base is larger.base
    assert workspace.array("a", (3,), np.float64).dtype == np.float64  # one per precision


def test_a_workspace_keeps_no_more_than_its_bytes():
    # a process that once analysed a huge map must not hold its buffers for good
    workspace = Workspace(kept_bytes=1000)
    kept = workspace.array("a", (100,), np.float64)  # 800 bytes: kept
    assert np.shares_memory(kept, workspace.array("a", (50,), np.float64))
    fresh = workspace.array("b", (100,), np.float64)  # 800 more: over 1000, not kept
    assert not np.shares_memory(fresh, workspace.array("b", (100,), np.float64))
    bigger = workspace.array("a", (200,), np.float64)  # 1600 bytes alone: not kept either
    assert np.shares_memory(kept, workspace.array("a", (100,), np.float64))
    assert not np.shares_memory(bigger, kept)


def test_each_thread_has_its_own_workspace():
    import threading

    seen = []
    threads = [threading.Thread(target=lambda: seen.append(thread_workspace())) for _ in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert seen[0] is not seen[1] and thread_workspace() not in seen
    assert thread_workspace() is thread_workspace()


def test_bands_in_a_workspace_equal_the_fresh_ones_until_its_next_use():
    image = np.random.default_rng(1).standard_normal((160, 160)) ** 3
    other = np.random.default_rng(2).standard_normal((160, 160))
    workspace = Workspace()
    for transform in (lambda x, **k: ridgelet(x, 16, **k), lambda x, **k: curvelet(x, **k)):
        fresh = [band.coefficients for band in transform(image)]
        kept = transform(image, workspace=workspace)
        for band, expected in zip(kept, fresh, strict=True):
            np.testing.assert_array_equal(band.values.ravel(), expected)
        transform(other, workspace=workspace)  # the workspace's next use overwrites them
        pairs = zip(kept, fresh, strict=True)
        assert any(not np.array_equal(band.values.ravel(), e) for band, e in pairs)


def test_analyses_in_threads_at_once_equal_the_serial_ones():
    # analyse_map keeps the bands' coefficients in its thread's workspace
    images = [np.random.default_rng(seed).standard_normal((256, 256)) ** 3 for seed in range(3)]
    serial = [analyse_map(image)["kurtosis"].to_numpy() for image in images]
    with ThreadPoolExecutor(3) as pool:
        together = list(pool.map(lambda x: analyse_map(x)["kurtosis"].to_numpy(), images * 2))
    for index, kurtosis in enumerate(together):
        np.testing.assert_array_equal(kurtosis, serial[index % 3])
