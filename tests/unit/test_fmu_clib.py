"""The C pieces of the FMU through ctypes: resource-URI parser, table file reader, table evaluator."""

from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest

from fmu.tablefile import fnv1a64, write_table_file
from itvms.table import StiffnessTable
from tests.fmu_support import TableStruct, clib, reference_table


@pytest.fixture(scope="module")
def lib():
    return clib()


def _uri(lib, uri: str, size: int = 4096):
    buf = ctypes.create_string_buffer(size)
    rc = lib.uri_to_path(uri.encode(), buf, size)
    return buf.value.decode() if rc == 0 else None


@pytest.mark.parametrize(
    "uri, path",
    [
        ("file:///tmp/fmu/resources", "/tmp/fmu/resources/"),
        ("file:///tmp/fmu/resources/", "/tmp/fmu/resources/"),
        ("file:/tmp/fmu/resources/", "/tmp/fmu/resources/"),
        ("file://localhost/tmp/x/", "/tmp/x/"),
        ("file:///tmp/with%20space/r%C3%A9s/", "/tmp/with space/rés/"),
        ("file:///tmp/with space/", "/tmp/with space/"),
        ("file:///tmp/a%2fb/", "/tmp/a/b/"),
        ("file:///C:/Temp/res/", "C:/Temp/res/"),
    ],
)
def test_uri_to_path(lib, uri, path):
    assert _uri(lib, uri) == path


@pytest.mark.parametrize(
    "uri",
    [
        "http://x/y",
        "file://otherhost/share/",
        "file:relative/path",
        "/plain/path",
        "file:///bad%zzescape",
        "file:///nul%00byte",
        "",
    ],
)
def test_uri_to_path_rejects(lib, uri):
    assert _uri(lib, uri) is None


def test_uri_to_path_buffer_too_small(lib):
    assert _uri(lib, "file:///tmp/a/long/enough/path/", size=8) is None


def _load(lib, path):
    t = TableStruct()
    err = ctypes.create_string_buffer(512)
    rc = lib.table_load_file(ctypes.byref(t), str(path).encode(), err, 512)
    return rc, t, err.value.decode()


def test_table_file_round_trip_and_bit_identical_evaluation(lib, tmp_path):
    table = reference_table()
    rc, t, err = _load(lib, write_table_file(table, tmp_path / "t.bin"))
    assert rc == 0, err
    try:
        assert t.n == table.n_angles and t.nb == table.breakpoints_rad.size
        assert t.hash.decode() == table.content_hash
        f = table.scalar_evaluator()
        rng = np.random.default_rng(1)
        thetas = list(rng.uniform(-20.0, 60.0, 3000))
        for b in table.breakpoints_rad:  # both sides of every breakpoint, unwrapped too
            for rev in (0, 3):
                for d in (-1e-9, -1e-13, 0.0, 1e-13, 1e-9):
                    thetas.append(b + 2 * math.pi * rev + d)
        got = np.array([lib.table_eval(ctypes.byref(t), th, 0.0) for th in thetas])
        want = np.array([f(th) for th in thetas])
        # same floating-point operations as StiffnessTable.scalar_evaluator: bit-identical
        np.testing.assert_array_equal(
            got, want, err_msg="C table_eval differs from StiffnessTable.scalar_evaluator"
        )
    finally:
        lib.table_free(ctypes.byref(t))


def test_segment_evaluation_extends_the_branch(lib, tmp_path):
    """Beyond the segment end the branch of its own side is extended linearly (no jump)."""
    table = reference_table()
    rc, t, err = _load(lib, write_table_file(table, tmp_path / "t.bin"))
    assert rc == 0, err
    try:
        b0, b1 = table.breakpoints_rad[1], table.breakpoints_rad[2]
        h = 2 * math.pi / table.n_angles
        left = lib.table_eval_segment(ctypes.byref(t), b1 - 1e-12, b0, b1, 0.0)
        beyond = lib.table_eval_segment(ctypes.byref(t), b1 + 1e-12, b0, b1, 0.0)
        natural = lib.table_eval(ctypes.byref(t), b1 + 1e-12, 0.0)
        assert abs(beyond - left) < 1e-6 * left, "segment evaluation must continue the left branch"
        assert abs(natural - beyond) > 1e6, "the table jumps at the breakpoint"
        below = lib.table_eval_segment(ctypes.byref(t), b0 - 0.3 * h, b0, b1, 0.0)
        at = lib.table_eval(ctypes.byref(t), b0, 0.0)
        assert abs(below - at) < 0.05 * at
    finally:
        lib.table_free(ctypes.byref(t))


@pytest.mark.parametrize(
    "corrupt, message",
    [
        (lambda d: b"XXXXXXXX" + d[8:], "bad magic"),
        (lambda d: d[:-9], "size"),
        (lambda d: d[:200] + bytes([d[200] ^ 1]) + d[201:], "checksum"),
        (lambda d: d[:8] + (3).to_bytes(4, "little") + d[12:], "version"),
        (lambda d: b"", "corrupt"),
    ],
)
def test_corrupt_table_file(lib, tmp_path, corrupt, message):
    good = write_table_file(reference_table(), tmp_path / "good.bin").read_bytes()
    bad = tmp_path / "bad.bin"
    bad.write_bytes(corrupt(good))
    rc, _, err = _load(lib, bad)
    assert rc == -1 and message in err and "bad.bin" in err, err


def test_missing_table_file(lib, tmp_path):
    rc, _, err = _load(lib, tmp_path / "none.bin")
    assert rc == -1 and "not found" in err


def load_axis_table():
    """The reference table with a 3-point load axis: k(theta, F) = k(theta) (0.9, 1.0, 1.08)."""
    t = reference_table()
    k = np.outer([0.9, 1.0, 1.08], t.k)
    return StiffnessTable(
        t.angle_rad, k, k, t.breakpoints_rad, load_N=[500.0, 2000.0, 5000.0], metadata=t.metadata
    )


def test_load_axis_file_bit_identical_to_scalar_evaluator(lib, tmp_path):
    table = load_axis_table()
    rc, t, err = _load(lib, write_table_file(table, tmp_path / "t.bin"))
    assert rc == 0, err
    try:
        assert t.nl == 3
        f = table.scalar_evaluator()
        rng = np.random.default_rng(2)
        pts = list(zip(rng.uniform(-10.0, 20.0, 2000), rng.uniform(0.0, 7000.0, 2000), strict=True))
        pts += [
            (b + d, F) for b in table.breakpoints_rad for d in (-1e-13, 0.0) for F in (500.0, 2000.0, 6000.0)
        ]
        got = np.array([lib.table_eval(ctypes.byref(t), th, F) for th, F in pts])
        want = np.array([f(th, F) for th, F in pts])
        np.testing.assert_array_equal(
            got, want, err_msg="C k(theta, F) differs from StiffnessTable.scalar_evaluator"
        )
    finally:
        lib.table_free(ctypes.byref(t))


def _with_k0(data: bytes, n: int) -> bytes:
    """The table file with k[3] = 0 and a valid checksum."""
    off = 104 + 8 * n + 8 * 3
    body = data[:off] + bytes(8) + data[off + 8 : -8]
    return body + fnv1a64(body).to_bytes(8, "little")


def test_c_loader_rejects_what_python_rejects(lib, tmp_path):
    """k must be finite and > 0 (as itvms.table.StiffnessTable requires): k = 0 is rejected."""
    table = reference_table()
    good = write_table_file(table, tmp_path / "good.bin").read_bytes()
    bad = tmp_path / "k0.bin"
    bad.write_bytes(_with_k0(good, table.n_angles))
    rc, _, err = _load(lib, bad)
    assert rc == -1 and "> 0 N/m" in err, err
