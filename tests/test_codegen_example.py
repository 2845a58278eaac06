"""The example program's input (templates/main.c.j2, issue 18 item 4): a malformed --noise or
--replay file stops it at the bad line with one line "FILE:LINE:COLUMN: expected ..., found ..."
and exit status 2, before that line is used; a sample the station refuses prints nothing (no
uninitialised or stale commands: valgrind clean); option values out of range exit 2.

One small package (the tiny spec: one robot, 8 values a replay line, 7 a noise line), built
once by its Makefile with the strict flags."""

from __future__ import annotations

import shutil
import subprocess

import pytest
from conftest import SMALL_GROUND, write_spec

from mrsgen.codegen import generate, write_package
from mrsgen.loop import record_noise
from mrsgen.spec import load_spec

STRICT = "-std=c99 -Wall -Wextra -pedantic -Werror -O2"
ENV = {"PATH": "/usr/bin:/bin"}
#: replay lines of the tiny team (t, y: range and bearing, y_valid, u_odometry, xi_odometry)
SAMPLES = ["0 1.8 0.98 1 0 0 0 0", "0.1 1.81 0.97 1 0.1 0.02 0.1 0.05",
           "0.2 1.82 0.96 1 0.1 0.02 0.1 0.05", "0.3 1.83 0.95 1 0.1 0.02 0.1 0.05"]

pytestmark = pytest.mark.skipif(shutil.which("cc") is None or shutil.which("make") is None,
                                reason="needs cc and make")


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    """(the tiny package's example program, a valid noise file of it, a scratch directory)."""
    work = tmp_path_factory.mktemp("example")
    spec_path = write_spec(work / "tiny.yaml", SMALL_GROUND)
    spec = load_spec(spec_path)
    package = work / "tiny"
    write_package(generate(spec, "tiny.yaml"), package)
    subprocess.run(["make", "-s", "-j2", "tiny_example", f"CFLAGS={STRICT}"], cwd=package,
                   env=ENV, check=True, capture_output=True)
    noise = record_noise(work / "run.noise", spec, seed=0)
    return package / "tiny_example", noise, work


def run(exe, *args, prefix=()):
    return subprocess.run([*prefix, str(exe), *map(str, args)], env=ENV, capture_output=True,
                          text=True, timeout=120)


def edited(path, number: int, word: int | None, new: str | None, out) -> tuple:
    """path with word `word` (from 0; None: a new word at the end) of line `number` (from 1)
    replaced by new (None: removed), and the column (from 1) a refusal names: the word's, or
    just past the line's end when it was removed."""
    lines = path.read_text().splitlines()
    words = lines[number - 1].split(" ")
    if word is None:
        words.append(new)
    elif new is None:
        del words[word]
    else:
        words[word] = new
    lines[number - 1] = " ".join(words)
    out.write_text("\n".join(lines) + "\n")
    at = len(words) - 1 if word is None else word
    column = len(lines[number - 1]) + 1 if new is None else 1 + sum(len(w) + 1 for w in words[:at])
    return out, column


@pytest.mark.parametrize("word, new, expected", [
    (2, "abc", "expected a finite number (n_y, value 3 of 7), found 'abc'"),
    (1, "nan", "expected a finite number (n_y, value 2 of 7), found 'nan'"),
    (3, "inf", "expected a finite number (n_u, value 4 of 7), found 'inf'"),
    (6, "1e999", "expected a finite number (n_xi, value 7 of 7), found '1e999'"),
    (6, None, "expected a finite number (n_xi, value 7 of 7), found the end of the line"),
    (None, "0.5", "expected the end of the line after its 7 values, found '0.5'"),
    (0, "5", "expected the sample's number 4 (k), found '5'"),
])
def test_a_malformed_noise_line_exits_2_naming_its_line_and_column(example, word, new,
                                                                  expected):
    """Line 6 (sample 4) of a noise file simulate wrote, one word changed."""
    exe, noise, work = example
    bad, column = edited(noise, 6, word, new, work / "bad.noise")
    result = run(exe, "--noise", bad)
    assert result.returncode == 2, result.stdout + result.stderr
    assert result.stderr == f"{bad}:6:{column}: {expected}\n"
    assert result.stdout == ""


def test_a_noise_file_that_ends_early_or_has_a_wrong_first_line_exits_2(example):
    exe, noise, work = example
    lines = noise.read_text().splitlines()
    short = work / "short.noise"
    short.write_text("\n".join(lines[:11]) + "\n")
    result = run(exe, "--noise", short)
    assert result.returncode == 2
    assert result.stderr == f"{short}:12: expected sample 10's line, found the end of the file\n"
    head, column = edited(noise, 1, None, "extra", work / "head.noise")
    result = run(exe, "--noise", head)
    assert result.returncode == 2 and result.stderr.startswith(
        f"{head}:1:{column}: expected a first line 'mrsgen-noise tiny 1 2 2 2 SAMPLES'")
    assert result.stderr.endswith(", found 'extra'\n")
    good = run(exe, "--noise", noise, "--steps", 5)
    assert good.returncode == 0 and "status: ok" in good.stdout, good.stderr


def replay(work, lines: list[str], name: str = "inputs.txt"):
    path = work / name
    path.write_text("\n".join(["estimate ekf", *lines]) + "\n")
    return path


@pytest.mark.parametrize("line, word, new, expected", [
    ("0.1 1.81 x9 1 0.1 0.02 0.1 0.05", 2, "x9", "expected a number (y, value 3 of 8), found 'x9'"),
    ("0.1 1.81 0.97 1 0.1 0.02 0.1", 7, None,
     "expected a number (xi_odometry, value 8 of 8), found the end of the line"),
    ("0.1 1.81 0.97 1 0.1 0.02 0.1 0.05 7", 8, "7",
     "expected the end of the line after its 8 values, found '7'"),
    ("0.1 1.81 0.97 0.5 0.1 0.02 0.1 0.05", 3, "0.5",
     "expected 0 or 1 (y_valid, value 4 of 8), found '0.5'"),
    ("0.1 1e999 0.97 1 0.1 0.02 0.1 0.05", 1, "1e999",
     "expected a number within a double's range (y, value 2 of 8), found '1e999'"),
])
def test_a_malformed_replay_line_exits_2_at_its_line(example, line, word, new, expected):
    """Caught at its own line (the third of the file): the samples before it are printed, it
    and those after it are not."""
    exe, _, work = example
    path = replay(work, [SAMPLES[0], line, *SAMPLES[2:]])
    words = line.split(" ")
    column = 1 + sum(len(w) + 1 for w in words[:word]) - (new is None)
    result = run(exe, "--replay", path)
    assert result.returncode == 2, result.stdout + result.stderr
    assert result.stderr == f"{path}:3:{column}: {expected}\n"
    assert len(result.stdout.splitlines()) == 1


def test_a_refused_replay_line_prints_nothing(example):
    """A first line whose t is NaN and a later one whose t goes back: the station refuses both
    (changing nothing); what is printed is exactly the run without them, and the exit status
    says a step failed."""
    exe, _, work = example
    clean = run(exe, "--replay", replay(work, SAMPLES, "clean.txt"))
    assert clean.returncode == 0 and len(clean.stdout.splitlines()) == len(SAMPLES)
    refused = [SAMPLES[0].replace("0 ", "nan ", 1), *SAMPLES[:3],
               SAMPLES[1].replace("0.1 ", "0.15 ", 1), SAMPLES[3]]
    path = replay(work, refused, "refused.txt")
    result = run(exe, "--replay", path)
    assert result.returncode == 1
    assert result.stdout == clean.stdout
    notes = result.stderr.splitlines()
    assert [n.split(": ")[0] for n in notes] == [f"{path}:2", f"{path}:6"]
    assert all(n.endswith("nothing printed for it") and "the station refused" in n
               for n in notes)


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind is not installed")
def test_a_refused_first_replay_line_is_valgrind_clean(example):
    """Before: 2,778 uninitialised reads (the commands of a step that never happened printed).
    The program's own status is 1 (a refused step), valgrind's would be 99."""
    exe, _, work = example
    path = replay(work, [SAMPLES[0].replace("0 ", "nan ", 1), SAMPLES[1]], "first.txt")
    result = run(exe, "--replay", path,
                 prefix=("valgrind", "--error-exitcode=99", "--track-origins=yes"))
    assert result.returncode == 1, result.stderr
    assert "ERROR SUMMARY: 0 errors" in result.stderr
    assert len(result.stdout.splitlines()) == 1


@pytest.mark.parametrize("option, value", [
    ("--seed", "18446744073709551616"), ("--seed", "-1"), ("--seed", "1e3"),
    ("--steps", "0"), ("--steps", "31"), ("--steps", "99999999999999999999999")])
def test_option_values_out_of_range_exit_2(example, option, value):
    exe, _, _ = example
    result = run(exe, option, value)
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr.splitlines()[0].startswith("expected a whole number in [")
    assert result.stderr.splitlines()[0].endswith(f"found '{value}'")


def test_the_largest_seed_is_taken(example):
    exe, _, _ = example
    result = run(exe, "--seed", "18446744073709551615", "--steps", "30", "--ekf")
    assert result.returncode == 0, result.stderr
    assert "seed 18446744073709551615 (xoshiro256**)" in result.stdout
