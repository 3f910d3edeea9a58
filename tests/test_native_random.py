"""fmus/native/common/qcs_numpy_random.h draws numpy's numbers: a small C driver, compiled here with the native
FMUs' flags, prints its draws as raw doubles / 64-bit words, and they equal numpy's (numpy.random.default_rng,
spawn, random_raw, random, standard_normal, normal) bit for bit: for seeds of one and two 32-bit words, for
spawned children and grandchildren, and for 10^6 normals of one stream, which pass through the ziggurat's wedge
and its tail. The driver is built twice, with unsigned __int128 and with the two-64-bit-halves fallback."""
import importlib.util
import re
import subprocess

import numpy as np
import pytest

from orchestrator.fmi import build
from tests.conftest import ROOT

COMMON = ROOT / "fmus" / "native" / "common"
TABLES = COMMON / "qcs_ziggurat_tables.h"

DRIVER = r"""
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "qcs_numpy_random.h"

/* driver SEED SPAWN_PATH KIND COUNT [LOC SCALE]: SPAWN_PATH "-" or "i.j...": child i of spawn(i + 1), ...;
 * KIND raw | double | normal | gauss; writes COUNT raw 8-byte values to stdout. For normal, stderr gets how
 * many draws' first 64-bit word fell in a strip's core, in the wedge of a strip, or in the base strip's tail. */
int main(int argc, char **argv) {
    QcsRandom g, children[64];
    unsigned long long seed = strtoull(argv[1], NULL, 10), core = 0, wedge = 0, tail = 0;
    long count = atol(argv[4]), i;
    double loc = argc > 6 ? strtod(argv[5], NULL) : 0.0, scale = argc > 6 ? strtod(argv[6], NULL) : 1.0;
    char *path = argv[2], *next;
    qcs_random_seed(&g, seed);
    while (strcmp(path, "-") != 0 && *path) {
        long index = strtol(path, &next, 10);
        if (qcs_random_spawn(&g, (size_t)index + 1, children) != 0) return 3;
        g = children[index];
        path = *next ? next + 1 : next;
    }
    for (i = 0; i < count; i++) {
        double d;
        uint64_t u;
        if (!strcmp(argv[3], "raw")) {
            u = qcs_random_next_uint64(&g);
            fwrite(&u, 8, 1, stdout);
            continue;
        }
        if (!strcmp(argv[3], "double")) {
            d = qcs_random_next_double(&g);
        } else if (!strcmp(argv[3], "normal")) {
            QcsRandom peek = g; /* the first word of this draw decides its path */
            uint64_t r = qcs_random_next_uint64(&peek);
            int strip = (int)(r & 0xff);
            uint64_t magnitude = (r >> 9) & 0x000fffffffffffffull;
            if (magnitude < qcs_ziggurat_normal_k[strip]) core++;
            else if (strip == 0) tail++;
            else wedge++;
            d = qcs_random_standard_normal(&g);
        } else {
            d = qcs_random_normal(&g, loc, scale);
        }
        fwrite(&d, 8, 1, stdout);
    }
    fprintf(stderr, "%llu %llu %llu\n", core, wedge, tail);
    return 0;
}
"""

SEEDS = (0, 1, 7, 2**32 - 1, 2**32, 2**63 + 5, 12345678901234567890, 2**64 - 1)


@pytest.fixture(scope="module", params=["int128", "two_halves"])
def driver(request, tmp_path_factory):
    folder = tmp_path_factory.mktemp(f"random_{request.param}")
    (folder / "driver.c").write_text(DRIVER)
    flags = [f for f in build.C_FLAGS if f not in ("-shared", "-fPIC", "-fvisibility=hidden")]
    fallback = ["-DQCS_RANDOM_NO_INT128"] if request.param == "two_halves" else []
    target = folder / "driver"
    cmd = [*build._compiler(), *flags, *build.NATIVE_DEFINES, *fallback, "-Wall", "-Wextra", "-Werror",
           "-I", str(COMMON), str(folder / "driver.c"), "-o", str(target), *build.NATIVE_LIBRARIES]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    # each build took the arithmetic it is named for
    macros = subprocess.run([*cmd[:-4], "-E", "-dM", cmd[-4]], capture_output=True, text=True).stdout
    assert f"#define QCS_RANDOM_INT128 {1 if request.param == 'int128' else 0}" in macros.splitlines()

    def draw(seed, kind, count, path="-", loc=None, scale=None):
        args = [str(target), str(seed), path, kind, str(count)] + ([repr(loc), repr(scale)] if loc is not None else [])
        proc = subprocess.run(args, capture_output=True, timeout=60)
        assert proc.returncode == 0, proc.stderr
        values = np.frombuffer(proc.stdout, dtype=np.uint64 if kind == "raw" else np.float64)
        assert values.size == count
        return values, [int(n) for n in proc.stderr.split()]

    draw.target = target
    return draw


def numpy_generator(seed, path="-"):
    g = np.random.default_rng(seed)
    if path != "-":
        for index in (int(i) for i in path.split(".")):
            g = g.spawn(index + 1)[index]
    return g


@pytest.mark.parametrize("seed", SEEDS)
def test_the_raw_stream_and_uniforms_are_numpys_for_every_seed(driver, seed):
    raw, _ = driver(seed, "raw", 1000)
    assert raw.tobytes() == numpy_generator(seed).bit_generator.random_raw(1000).tobytes()
    uniforms, _ = driver(seed, "double", 1000)
    assert uniforms.tobytes() == numpy_generator(seed).random(1000).tobytes()


@pytest.mark.parametrize("seed", SEEDS)
def test_standard_normals_are_numpys_for_every_seed(driver, seed):
    normals, _ = driver(seed, "normal", 5000)
    assert normals.tobytes() == numpy_generator(seed).standard_normal(5000).tobytes()


@pytest.mark.parametrize("seed", (0, 2**63 + 5))
@pytest.mark.parametrize("path", ["0", "1", "4", "1.0", "1.2", "0.3.1", "2.0.1.0.0.0.0.1"])
def test_spawned_children_and_grandchildren_draw_numpys_streams(driver, seed, path):
    normals, _ = driver(seed, "normal", 300, path)
    assert normals.tobytes() == numpy_generator(seed, path).standard_normal(300).tobytes()
    # the sensors' pattern: default_rng(seed).spawn(2) gives two different streams
    other = path[:-1] + str(int(path[-1]) + 1)
    assert normals.tobytes() != numpy_generator(seed, other).standard_normal(300).tobytes()


def test_spawn_keys_deeper_than_the_struct_holds_are_refused(driver):
    proc = subprocess.run([str(driver.target), "3", "0.0.0.0.0.0.0.0.0", "normal", "1"], capture_output=True)
    assert proc.returncode == 3  # qcs_random_spawn said -1 at the ninth level


def test_a_million_normals_through_core_wedge_and_tail_are_numpys(driver):
    n = 10**6
    normals, (core, wedge, tail) = driver(2**63 + 5, "normal", n)
    expected = numpy_generator(2**63 + 5).standard_normal(n)
    assert normals.tobytes() == expected.tobytes()
    assert core + wedge + tail == n
    # each strip is drawn 1/256 of the time and its core k_i / 2^52 of that; strip 0's rest is the tail
    k = np.array([int(m, 16) for m in re.findall(r"0x([0-9A-F]{16})u", TABLES.read_text())[:256]], dtype=float) / 2**52
    p_core, p_tail = k.mean(), (1 - k[0]) / 256
    for count, p in ((core, p_core), (tail, p_tail), (wedge, 1 - p_core - p_tail)):
        assert abs(count - n * p) < 5 * np.sqrt(n * p * (1 - p))  # binomial: 5 standard deviations
    assert wedge > 10000 and tail > 200  # 1.5 % and 0.03 % of the draws
    r = 3.6541528853610088
    assert (np.abs(normals) > r).sum() > 50  # some tail draws were accepted: they are the values beyond r


@pytest.mark.parametrize("loc, scale", [(0.0, 1.0), (1.5, 0.02), (-3.0, 250.0), (0.0, 0.0)])
def test_normal_is_loc_plus_scale_times_a_standard_normal(driver, loc, scale):
    values, _ = driver(42, "gauss", 2000, "-", loc, scale)
    assert values.tobytes() == numpy_generator(42).normal(loc, scale, 2000).tobytes()


def test_the_committed_tables_are_what_the_script_writes():
    spec = importlib.util.spec_from_file_location("gen_ziggurat", COMMON / "gen_ziggurat.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.header(module.tables()) == TABLES.read_text()
