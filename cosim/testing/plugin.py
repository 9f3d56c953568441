"""The cosim pytest plugin (registered through the ``pytest11`` entry point).

A test that takes the ``flyability_case`` fixture runs once per (scenario file, planner):

- scenarios: the ``*.yaml`` files of ``--scenarios DIR``, default the repository's
  ``scenarios/``;
- golden files: ``--golden DIR``; else ``DIR/golden/`` for ``--scenarios DIR``; else the
  test module's ``FLYABILITY_GOLDEN_DIR``;
- ``--update-golden`` rewrites the golden files (only the quantities that moved) instead of
  comparing, and lists the files it changed at the end of the run.

Every case is marked ``flyability``; dynamic missions (``mission.dynamic``) are also marked
``slow``, so ``-m "not slow"`` is the quick subset. Outside the repository, the same checks run
from the package: ``python -m pytest --pyargs cosim.testing.suite --scenarios DIR``.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import pytest

if TYPE_CHECKING:
    from cosim.testing.flyability import Case, CaseResult

# The flight stack (JSBSim, planners) is imported only when a flyability test is collected:
# the plugin is loaded by every pytest run in an environment where cosim is installed.

_WRITTEN = pytest.StashKey[list]()


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("cosim", "cosim flyability checks")
    group.addoption("--scenarios", action="store", default=None, metavar="DIR",
                    help="folder of scenario YAML files for the flyability checks "
                         "(default: the repository's scenarios/); golden files in DIR/golden/")
    group.addoption("--golden", action="store", default=None, metavar="DIR",
                    help="folder of the flyability golden files (default: DIR/golden/ with --scenarios, "
                         "else the suite's own)")
    group.addoption("--update-golden", action="store_true", default=False,
                    help="rewrite the flyability golden files from this run instead of comparing")


def pytest_configure(config: pytest.Config) -> None:
    # Declared here too, so a user's project needs no ini entry for them.
    config.addinivalue_line("markers", "flyability: plan-fly-compare regression checks against golden files")
    config.addinivalue_line("markers", "slow: flies JSBSim for many simulated seconds (deselect with -m 'not slow')")
    config.stash[_WRITTEN] = []


def scenarios_dir(config: pytest.Config) -> Path | None:
    """The ``--scenarios`` folder, or None."""
    value = config.getoption("--scenarios")
    return Path(value) if value else None


def flyability_cases(config: pytest.Config, default_golden_dir: Path | None,
                     module_file: str | None = None) -> list[Case]:
    """Every (scenario file, planner) of the suite, with its golden file and override;
    ``module_file`` is the test module's file (it names the suite in the regenerate command)."""
    from cosim.scenario.aircraft_path import examples_dir
    from cosim.testing.flyability import OVERRIDES_FILE, PLANNERS, Case, load_overrides

    user_dir = scenarios_dir(config)
    sdir = user_dir if user_dir is not None else examples_dir()
    if config.getoption("--golden"):
        gdir = Path(config.getoption("--golden"))
    elif user_dir is not None:
        gdir = user_dir / "golden"
    elif default_golden_dir is not None:
        gdir = Path(default_golden_dir)
    else:
        raise pytest.UsageError("the flyability suite needs --scenarios DIR (golden files in DIR/golden/)")
    if not sdir.is_dir():
        raise pytest.UsageError(f"--scenarios {sdir}: not a folder")
    files = sorted([*sdir.glob("*.yaml"), *sdir.glob("*.yml")])
    if not files:
        raise pytest.UsageError(f"--scenarios {sdir}: no *.yaml scenario files")
    regenerate = _regenerate_command(config, module_file)
    overrides = load_overrides(gdir / OVERRIDES_FILE)
    return [Case(f, p, gdir, overrides.get(f"{f.stem}-{p}"), regenerate) for f in files for p in PLANNERS]


def _regenerate_command(config: pytest.Config, module_file: str | None) -> str:
    """The command that regenerates the golden files of this run's suite, naming the suite as
    this run did: without it, ``python -m pytest --scenarios DIR --update-golden`` collects
    no test ("no tests ran", "every golden file is up to date") and writes nothing."""
    from cosim.testing.golden import REGENERATE

    if not config.getoption("--scenarios") and not config.getoption("--golden"):
        return REGENERATE
    args = ["python -m pytest"]
    if module_file is not None:
        args.append(_suite_argument(Path(module_file)))
    for opt in ("--scenarios", "--golden"):
        if config.getoption(opt):
            args.append(f"{opt} {config.getoption(opt)}")
    return " ".join(args + ["--update-golden"])


def _suite_argument(module_file: Path) -> str:
    """The packaged suite by its module (``--pyargs``), a test module's folder by its path."""
    from cosim.testing import suite

    if module_file.resolve() == Path(suite.__file__).resolve():
        return "--pyargs cosim.testing.suite"
    folder = module_file.resolve().parent
    try:
        return str(folder.relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(folder)


def _marks(case: Case) -> list[pytest.MarkDecorator]:
    marks = [pytest.mark.flyability]
    try:
        dynamic = case.scenario().mission.dynamic
    except Exception:  # noqa: BLE001 - an invalid file is reported by the test itself, not at collection
        dynamic = False
    if dynamic:
        marks.append(pytest.mark.slow)
    return marks


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    if "flyability_case" not in metafunc.fixturenames:
        return
    cases = flyability_cases(metafunc.config, getattr(metafunc.module, "FLYABILITY_GOLDEN_DIR", None),
                             getattr(metafunc.module, "__file__", None))
    metafunc.parametrize("flyability_case", [pytest.param(c, id=c.id, marks=_marks(c)) for c in cases],
                         indirect=True)


class FlyabilityCase:
    """The ``flyability_case`` fixture: one case, bound to this run's options."""

    def __init__(self, case: Case, config: pytest.Config) -> None:
        self.case = case
        self.update = bool(config.getoption("--update-golden"))
        self._written: list = config.stash[_WRITTEN]

    def run(self) -> CaseResult:
        """Plan, check, fly and compare (see :func:`cosim.testing.flyability.run_case`)."""
        from cosim.testing.flyability import run_case

        return run_case(self.case)

    def verify(self) -> CaseResult:
        """Run the case and fail with the tables of what is wrong.

        Hard failures (a decoupled plan with a pre-flight issue, a diverged aircraft) fail
        even with ``--update-golden``: a golden file cannot bless them.
        """
        from cosim.errors import NoPlanError
        from cosim.testing.flyability import golden_failures, hard_failures, update_golden

        o = self.case.override
        try:
            r = self.run()
        except NoPlanError as exc:
            if o is not None and o.not_reproducible:
                pytest.xfail(f"{self.case.id} is not reproducible ({o.not_reproducible}); this time: {exc}")
            raise
        hard = hard_failures(r)
        if hard:
            pytest.fail("\n\n".join(hard), pytrace=False)
        if self.update:
            if o is not None and o.not_reproducible:
                pytest.skip(f"{self.case.id}: no golden file is kept: {o.not_reproducible}")
            if update_golden(r):
                self._written.append(self.case.golden_path)
            return r
        moved = golden_failures(r)
        if moved and o is not None and o.not_reproducible:
            pytest.xfail(f"{self.case.id} is not reproducible: {o.not_reproducible}")
        if moved:
            pytest.fail("\n\n".join(moved), pytrace=False)
        return r


@pytest.fixture
def flyability_case(request: pytest.FixtureRequest) -> FlyabilityCase:
    """One (scenario, planner) of the flyability suite; see :class:`FlyabilityCase`."""
    return FlyabilityCase(request.param, request.config)


def pytest_terminal_summary(terminalreporter, exitstatus: int, config: pytest.Config) -> None:  # noqa: ANN001
    if not config.getoption("--update-golden"):
        return
    written = config.stash.get(_WRITTEN, [])
    terminalreporter.section("flyability golden files")
    if written:
        terminalreporter.write_line(f"rewrote {len(written)} golden file(s) (review with git diff):")
        for p in written:
            terminalreporter.write_line(f"  {p}")
    else:
        terminalreporter.write_line("every golden file is up to date")
