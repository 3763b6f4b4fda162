"""Campaign files (rotorsim.campaign.spec, keys, values, variants) and their errors through the CLI.

References: issue 15 item 1 -- keys named as the rotor file's error messages name items
(1-based), checked against the rotor file before anything runs, an unknown item or key gets one
line with the closest valid name and exit 2, nothing written; values as lists, linspace,
logspace (numpy's definitions, written out here), uniform or normal draws from a seed; every
variant validated like a rotor file, an invalid one a recorded row.
"""
import contextlib
import itertools
import json
from dataclasses import dataclass

import numpy as np
import pytest

from rotorsim import load_rotor
from rotorsim.assembly import assemble
from rotorsim.campaign import load_campaign, run, variants
from rotorsim.campaign.analyses import CriticalAnalysis
from rotorsim.campbell import critical_speeds
from rotorsim.cli import main

ROTOR = """\
name = "example 2 on springs, 4 elements"
[material]
E = 2.0e11
rho = 7810.0
[[section]]
length = 0.2
elements = 2
diameter = 0.015
[[section]]
length = 0.4
elements = 2
diameter = 0.015
[[disc]]
at = 0.2
mass = 1.0
Id = 0.005
Ip = 0.01
[[support]]
at = 0.0
type = "spring"
k = 1e7
[[support]]
at = 0.6
type = "spring"
k = 1e7
"""
SWEEP = """\
rotor = "rotor.toml"
modes = 1
[[vary]]
keys = ["support.1.k", "support.2.k"]
values = { logspace = [5.0, 7.0, 3] }
"""


def write(tmp_path, campaign: str, rotor: str = ROTOR):
    (tmp_path / "rotor.toml").write_text(rotor)
    path = tmp_path / "c.toml"
    path.write_text(campaign)
    return path


@pytest.mark.parametrize("vary, message", [
    ('keys = ["suport.1.k"]\nvalues = [1.0]', "unknown item 'suport' (did you mean 'support'?)"),
    ('keys = ["support.1.kk"]\nvalues = [1.0]', "support 1: unknown key 'kk' (did you mean 'k'?)"),
    ('keys = ["support.3.k"]\nvalues = [1.0]', "the rotor file has 2 [[support]] table(s), not 3"),
    ('keys = ["disc.1.type"]\nvalues = [1.0]', "disc 1: unknown key 'type'"),
    ('keys = ["section.2.diameter"]\nvalues = { uniform = [0.01, 0.02] }', "vary 1: uniform values are random"),
    ('keys = ["section.2.diameter"]\nvalues = { logspace = [1.0, 2.0] }', "logspace takes [a, b, n]"),
    ('keys = ["scheme"]\nvalues = ["lumped3"]', "scheme values must be among"),
])
def test_bad_keys_and_values_are_one_line_before_any_work(tmp_path, campaign_refused, vary, message):
    """Issue 15 item 1: a bad key or value is one stderr line naming the campaign file, the item and
    the closest valid name; exit 2; no results file written."""
    path = write(tmp_path, f'rotor = "rotor.toml"\n[[vary]]\n{vary}\n')
    campaign_refused(path, tmp_path / "r.parquet", message)


def test_grid_is_the_product_of_the_entries_with_numpys_definitions(tmp_path):
    """Reference: logspace [a, b, n] is 10**linspace(a, b, n), linspace [a, b, n] has step (b - a)/(n - 1)
    (written out here); the grid is every combination, the first entry varying slowest."""
    path = write(tmp_path, SWEEP + '[[vary]]\nkeys = ["disc.1.mass"]\nvalues = { linspace = [0.5, 1.5, 3] }\n')
    found = [(v.values["support.1.k"], v.values["support.2.k"], v.values["disc.1.mass"])
             for v in variants(load_campaign(path))]
    expected = [(k, k, m) for k, m in itertools.product([1e5, 1e6, 1e7], [0.5, 1.0, 1.5])]
    np.testing.assert_allclose(found, expected, rtol=1e-15)
    assert [v.index for v in variants(load_campaign(path))] == list(range(1, 10))


def test_random_draws_follow_the_seed_and_the_distribution(tmp_path):
    """samples = N draws N variants; the same seed gives the same draws, another seed others; 400 normal
    draws have mean and standard deviation within 4 standard errors of the asked ones; uniform draws stay
    inside [a, b]."""
    text = ('rotor = "rotor.toml"\nsamples = 400\nseed = {seed}\n[[vary]]\nkeys = ["disc.1.mass"]\n'
            'values = {{ normal = [1.0, 0.1] }}\n[[vary]]\nkeys = ["disc.1.Id"]\n'
            'values = {{ uniform = [0.004, 0.006] }}\n')
    draws = {seed: np.array([[v.values["disc.1.mass"], v.values["disc.1.Id"]]
                             for v in variants(load_campaign(write(tmp_path, text.format(seed=seed))))])
             for seed in (1, 2)}
    again = np.array([[v.values["disc.1.mass"], v.values["disc.1.Id"]]
                      for v in variants(load_campaign(write(tmp_path, text.format(seed=1))))])
    np.testing.assert_array_equal(draws[1], again)
    assert not np.array_equal(draws[1], draws[2])
    mass = draws[1][:, 0]
    assert len(mass) == 400
    assert abs(mass.mean() - 1.0) < 4 * 0.1 / 20 and abs(mass.std() - 0.1) < 4 * 0.1 / np.sqrt(800)
    assert draws[1][:, 1].min() >= 0.004 and draws[1][:, 1].max() <= 0.006


def test_invalid_variant_is_a_recorded_row(tmp_path):
    """Issue 15 item 1: a variant the rotor file's checks reject (a negative diameter, a section material's
    E) is a row with status "error" and the rotor file's message (model.py's wording), not a crash; the
    others are computed."""
    path = write(tmp_path, 'rotor = "rotor.toml"\nmodes = 1\n[[vary]]\nkeys = ["section.2.diameter"]\n'
                           'values = [0.015, -0.01]\n[[vary]]\nkeys = ["section.1.material.E"]\nvalues = [2e11, 0.0]\n')
    table = run(load_campaign(path)).to_pydict()
    assert table["status"] == ["ok", "error", "error", "error"]
    assert table["error"][1] == "section 1: material: E must be > 0, got 0.0"
    assert table["error"][2] == "section 2: diameter must be > 0, got -0.01"
    assert table["forward_1"][0] > 0 and table["forward_1"][1] is None


def test_plot_of_a_sweep_that_is_not_a_stiffness_sweep_is_refused_first(tmp_path, capsys):
    """--plot of a critical campaign needs a support stiffness sweep (a UCS map); anything else is refused
    before any variant runs, one line, exit 2, nothing written."""
    path = write(tmp_path, 'rotor = "rotor.toml"\n[[vary]]\nkeys = ["disc.1.mass"]\nvalues = [1.0, 2.0]\n')
    out = tmp_path / "r.parquet"
    code = main(["campaign", str(path), "-o", str(out), "--workers", "1", "--plot"])
    _, err = capsys.readouterr()
    assert code == 2 and "--plot: a UCS map needs" in err and not out.exists()


def test_resume_refuses_a_file_of_another_campaign(tmp_path, capsys):
    """--resume on a file written by a different campaign (another grid) is refused, and the file is left
    as it was (its fingerprint in the Parquet metadata differs)."""
    path = write(tmp_path, SWEEP)
    out = tmp_path / "r.parquet"
    assert main(["campaign", str(path), "-o", str(out), "--workers", "1", "--json"]) == 0
    assert json.loads(capsys.readouterr()[0])["variants"] == 3
    before = out.read_bytes()
    path.write_text(SWEEP.replace("7.0, 3", "8.0, 4"))
    code = main(["campaign", str(path), "-o", str(out), "--workers", "1", "--resume"])
    _, err = capsys.readouterr()
    assert code == 2 and "written by another campaign" in err and out.read_bytes() == before


def test_pinned_support_stiffness_is_refused_and_wide_normal_draws_warned(tmp_path, capsys):
    """Issue 15 item 1 / house rule: varying k of a pinned support is an error before any work (every
    variant would be invalid, model.py's rule "k and c apply to spring supports"); a normal distribution
    with P(value < 0) = Phi(-mean/std) above 1 % (here Phi(-1) = 15.9 %) is a one-line warning, and the
    campaign runs."""
    pinned = ROTOR.replace('type = "spring"\nk = 1e7', 'type = "pinned"', 1)
    path = write(tmp_path, SWEEP, pinned)
    code = main(["campaign", str(path), "-o", str(tmp_path / "r.parquet"), "--workers", "1"])
    _, err = capsys.readouterr()
    assert code == 2 and "support 1: key 'support.1.k': the support is pinned" in err
    path = write(tmp_path, 'rotor = "rotor.toml"\nsamples = 3\n[[vary]]\nkeys = ["disc.1.mass"]\n'
                           'values = { normal = [1.0, 1.0] }\n')
    code = main(["campaign", str(path), "-o", str(tmp_path / "r.parquet"), "--workers", "1"])
    _, err = capsys.readouterr()
    assert code == 0 and err == f"rotorsim: warning: {path}: vary 1: normal = [1, 1] draws 15.9 % of its " \
        "values below 0; those variants will be error rows\n"


def test_a_stiffness_of_1e100_is_a_pinned_support(tmp_path):
    """1e100 N/m springs: K's own Cholesky factor fails in floating point, but the ratio solver works from
    a QR factorization of the stiffness root (sqrt(k) = 1e50 in a row), so that variant's critical speed
    is the pinned-support rotor's, computed from a model without the springs."""
    path = write(tmp_path, SWEEP.replace("{ logspace = [5.0, 7.0, 3] }", "[1e6, 1e100, 1e10]"))
    table = run(load_campaign(path)).to_pydict()
    assert table["status"] == ["ok", "ok", "ok"]
    pinned = ROTOR.replace('type = "spring"\nk = 1e7', 'type = "pinned"')
    assert pinned.count("pinned") == 2
    (tmp_path / "pinned.toml").write_text(pinned)
    reference = critical_speeds(assemble(load_rotor(tmp_path / "pinned.toml")), 1).forward[0]
    assert table["forward_1"][1] == pytest.approx(reference, rel=1e-12)


@dataclass(frozen=True)
class _Singular:
    """The critical-speed analysis, except that a variant whose first support has k = 5e6 N/m raises what
    LAPACK raises on an exactly singular matrix (a real solve of one)."""

    inner: CriticalAnalysis

    def columns(self):
        return self.inner.columns()

    def evaluator(self):
        return contextlib.nullcontext(self.evaluate)

    def evaluate(self, rotor, scheme):
        if rotor.supports[0].k == 5e6:
            np.linalg.solve(np.zeros((2, 2)), np.ones(2))
        return self.inner.evaluate(rotor, scheme)


def test_variant_that_breaks_the_linear_algebra_is_a_recorded_row(tmp_path):
    """A numerical failure in one variant's analysis (here LAPACK's on a singular matrix) is an error row
    naming it, and the other variants are computed."""
    campaign = load_campaign(write(tmp_path, SWEEP.replace("{ logspace = [5.0, 7.0, 3] }", "[1e6, 5e6, 1e10]")))
    table = run(campaign, analysis=_Singular(CriticalAnalysis(1))).to_pydict()
    assert table["status"] == ["ok", "error", "ok"]
    assert table["error"][1].startswith("numerical failure (LinAlgError): ")


def test_other_commands_do_not_load_pyarrow_or_dask():
    """The campaign command's heavy libraries load only when it runs: a fresh interpreter that imports the
    command line (as every rotorsim command does) has neither pyarrow nor distributed in sys.modules."""
    import subprocess
    import sys

    code = "import sys, rotorsim.cli; print(sorted({'pyarrow', 'distributed'} & set(sys.modules)))"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"
