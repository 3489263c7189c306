"""Tests mirror modules (issue 24): every module of the package has a test module of its name in the mirrored folder
(``cubesat_res/a/b.py`` -> ``tests/a/test_b.py``), or is listed here with the test modules that exercise it (most
through the command, the pipeline or the study that uses it), or with the reason it has none of its own.

A new module fails this test until it has a test module or an entry; an entry whose test modules are gone, or a
module that has got a test module of its own (the entry is then stale), fails it too.
"""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "cubesat_res"

PACKAGE = "a package's docstring only"
TYPES = "type aliases only (no behaviour)"

#: module -> the test modules that exercise it, or why none does.
COVERED_BY: dict[str, tuple[str, ...] | str] = {
    "__init__.py": ("tests/test_api.py", "tests/test_docs.py", "tests/test_errors.py"),
    "analysis/__init__.py": PACKAGE,
    "analysis/atlas/__init__.py": PACKAGE,
    "analysis/atlas/bands.py": ("tests/analysis/test_atlas.py", "tests/analysis/test_atlas_signature.py"),
    "analysis/atlas/cells.py": (
        "tests/analysis/test_atlas.py",
        "tests/cli/test_exit_codes.py",
        "tests/analysis/test_atlas_signature.py",
    ),
    "analysis/atlas/study.py": (
        "tests/test_api_is_the_command.py",
        "tests/test_api.py",
    ),  # through the command or the study that uses it
    "analysis/check/__init__.py": PACKAGE,
    "analysis/check/advice.py": ("tests/analysis/test_check_advice.py",),
    "analysis/check/gate.py": (
        "tests/analysis/test_check.py",
        "tests/outputs/test_charts.py",
        "tests/analysis/test_verdicts.py",
    ),
    "analysis/check/hold.py": ("tests/models/test_attitude_hold.py",),
    "analysis/check/study.py": ("tests/cli/test_exit_codes.py",),
    "analysis/check/verdict.py": (
        "tests/cli/test_check_verdict_matrix.py",
        "tests/cli/test_check_ci.py",
    ),  # through the command or the study that uses it
    "analysis/torque_budget.py": ("tests/analysis/test_torque_budget_study.py", "tests/pipelines/test_budget.py"),
    "analysis/critical.py": (
        "tests/analysis/test_atlas.py",
        "tests/analysis/test_check.py",
        "tests/cli/test_exit_codes.py",
    ),
    "analysis/damping/__init__.py": PACKAGE,
    "analysis/damping/bdot.py": ("tests/analysis/test_verdicts.py", "tests/analysis/test_damp_studies.py"),
    "analysis/damping/bdot_runs.py": (
        "tests/test_interrupts.py",
        "tests/models/test_igrf.py",
        "tests/analysis/test_bdot.py",
    ),
    "analysis/damping/passive.py": ("tests/analysis/test_damping.py", "tests/analysis/test_verdicts.py"),
    "analysis/damping/relay.py": ("tests/analysis/test_relay.py",),
    "analysis/damping/studies.py": (
        "tests/analysis/test_damp_studies.py",
        "tests/cli/test_exit_codes.py",
        "tests/pipelines/test_damp_pipeline.py",
    ),
    "analysis/ensemble_plans.py": ("tests/analysis/test_simulate_run.py",),
    "analysis/environment.py": ("tests/analysis/test_planar.py",),  # through the command or the study that uses it
    "analysis/explore/__init__.py": (
        "tests/analysis/explore/test_run.py",
        "tests/outputs/test_explore_chart.py",
        "tests/analysis/explore/test_field.py",
    ),
    "analysis/explore/verdict.py": ("tests/pipelines/test_explore.py", "tests/analysis/explore/test_suggest.py"),
    "analysis/explore/dataset.py": (
        "tests/analysis/explore/test_result.py",
    ),  # through the command or the study that uses it
    "analysis/geomagnetic.py": ("tests/models/test_igrf.py",),
    "analysis/inspect.py": ("tests/cli/test_exit_codes.py",),
    "analysis/labelled.py": ("tests/test_api.py",),  # through the command or the study that uses it
    "analysis/monitor/__init__.py": PACKAGE,
    "analysis/monitor/decay.py": ("tests/analysis/test_monitor_tle_history.py",),
    "analysis/monitor/track.py": (
        "tests/cli/test_exit_codes.py",
        "tests/outputs/test_charts.py",
        "tests/analysis/test_monitor.py",
    ),
    "analysis/monitor/trend.py": (
        "tests/analysis/test_monitor_trend.py",
        "tests/analysis/test_monitor_guards.py",
    ),  # through the command or the study that uses it
    "analysis/monitor/verdict.py": (
        "tests/analysis/test_monitor_guards.py",
    ),  # through the command or the study that uses it
    "analysis/montecarlo/__init__.py": PACKAGE,
    "analysis/montecarlo/columns.py": ("tests/analysis/test_montecarlo_columns.py",),
    "analysis/montecarlo/run.py": (
        "tests/analysis/test_simulate_run.py",
        "tests/test_api.py",
        "tests/cli/test_exit_codes.py",
    ),
    "analysis/montecarlo/summary.py": (
        "tests/test_api.py",
        "tests/outputs/test_charts.py",
        "tests/outputs/test_exports.py",
    ),
    "analysis/reorient/__init__.py": (
        "tests/test_docs.py",
        "tests/cli/test_exit_codes.py",
        "tests/analysis/test_reorient.py",
    ),
    "analysis/reorient/flight.py": ("tests/analysis/test_simulate_run.py", "tests/analysis/test_reorient_spatial.py"),
    "analysis/reorient/plan.py": (
        "tests/test_docs.py",
        "tests/cli/test_exit_codes.py",
        "tests/analysis/test_reorient.py",
    ),
    "analysis/reorient/plan_inverse.py": ("tests/analysis/test_reorient.py", "tests/analysis/test_reorient_spatial.py"),
    "analysis/reorient/plan_min_energy.py": ("tests/analysis/test_reorient.py",),
    "analysis/reorient/plan_time_optimal.py": (
        "tests/analysis/test_reorient.py",
        "tests/analysis/test_reorient_spatial.py",
    ),
    "analysis/reorient/problem.py": (
        "tests/test_docs.py",
        "tests/analysis/test_reorient.py",
        "tests/analysis/test_reorient_turns.py",
    ),
    "analysis/reorient/program_check.py": (
        "tests/analysis/test_reorient.py",
    ),  # through the command or the study that uses it
    "analysis/reorient/spin_scan.py": (
        "tests/analysis/test_reorient_spatial.py",
    ),  # through the command or the study that uses it
    "analysis/results.py": ("tests/test_api.py",),  # through the command or the study that uses it
    "analysis/simulate/__init__.py": PACKAGE,
    "analysis/simulate/derived.py": (
        "tests/test_api.py",
        "tests/detection/test_kernels.py",
        "tests/analysis/test_simulate_run.py",
    ),
    "analysis/simulate/reduction.py": (
        "tests/analysis/test_simulate.py",
        "tests/analysis/test_simulate_run.py",
    ),  # through the command or the study that uses it
    "analysis/simulate/avoidance.py": ("tests/analysis/test_avoidance_loop.py",),
    "analysis/simulate/run.py": (
        "tests/analysis/test_simulate_run.py",
        "tests/test_interrupts.py",
        "tests/outputs/test_mcap.py",
    ),
    "analysis/simulate/inputs.py": (
        "tests/analysis/test_magnetic_flights.py",
        "tests/analysis/test_along_orbit_density.py",
        "tests/analysis/test_simulate_run.py",
    ),
    "analysis/simulate/series.py": ("tests/outputs/test_charts.py",),  # through the command or the study that uses it
    "analysis/simulate/types.py": (
        "tests/test_api.py",
        "tests/analysis/test_simulate_run.py",
        "tests/pipelines/test_simulate_pipeline.py",
    ),
    "choices.py": (
        "tests/cli/test_cli_foundation.py",
        "tests/pipelines/test_command_pipelines.py",
    ),  # through the command or the study that uses it
    "cli/__init__.py": ("tests/test_api.py", "tests/test_docs.py", "tests/test_layering.py"),
    "cli/__main__.py": ("tests/cli/test_exit_codes.py",),  # through the command or the study that uses it
    "cli/control.py": (
        "tests/cli/test_readme_exit_codes.py",
        "tests/analysis/test_reorient.py",
    ),  # through the command or the study that uses it
    "cli/core.py": ("tests/test_docs.py", "tests/test_docs_examples.py"),
    "cli/design.py": (
        "tests/cli/test_cli_foundation.py",
        "tests/cli/test_check_ci.py",
    ),  # through the command or the study that uses it
    "cli/ensemble.py": (
        "tests/cli/test_readme_exit_codes.py",
        "tests/analysis/test_montecarlo.py",
    ),  # through the command or the study that uses it
    "cli/monitor.py": (
        "tests/analysis/test_monitor_guards.py",
        "tests/cli/test_readme_exit_codes.py",
    ),  # through the command or the study that uses it
    "cli/parsing.py": ("tests/config/test_config.py",),
    "cli/simulate.py": (
        "tests/cli/test_readme_exit_codes.py",
        "tests/pipelines/test_simulate_pipeline.py",
    ),  # through the command or the study that uses it
    "config/__init__.py": ("tests/test_docs.py", "tests/test_errors.py", "tests/test_layering.py"),
    "config/field_paths.py": ("tests/config/test_config.py",),  # through the command or the study that uses it
    "config/fields.py": ("tests/pipelines/test_runs_and_inputs.py",),
    "config/lines.py": ("tests/cli/test_check_ci.py",),
    "config/loader.py": ("tests/analysis/test_reorient_turns.py",),
    "config/messages.py": (
        "tests/config/test_config.py",
        "tests/config/test_physical_inputs.py",
    ),  # through the command or the study that uses it
    "config/physical.py": ("tests/config/test_physical_inputs.py",),  # through the command or the study that uses it
    "config/schema_control.py": (
        "tests/models/test_control_laws.py",
        "tests/analysis/test_damp_studies.py",
        "tests/pipelines/test_damp_pipeline.py",
    ),
    "config/schema_ensemble.py": ("tests/config/test_config.py",),  # through the command or the study that uses it
    "config/schema_environment.py": (
        "tests/config/test_config.py",
        "tests/analysis/test_activity.py",
        "tests/config/test_epoch_activity_orbit.py",
    ),
    "config/schema_satellite.py": (
        "tests/config/test_config.py",
        "tests/config/test_physical_inputs.py",
    ),  # through the command or the study that uses it
    "config/schema_scenario.py": (
        "tests/numerics/test_integrate.py",
        "tests/pipelines/test_runs_and_inputs.py",
        "tests/config/test_epoch_activity_orbit.py",
    ),
    "config/sources.py": ("tests/test_provenance.py",),  # through the command or the study that uses it
    "constants.py": ("tests/test_basilisk.py", "tests/models/test_igrf.py", "tests/models/test_decay.py"),
    "defaults.py": ("tests/numerics/test_integrate.py",),
    "detection/__init__.py": (
        "tests/outputs/test_mcap.py",
        "tests/detection/test_detect.py",
        "tests/detection/test_kernels.py",
    ),
    "detection/batch.py": (
        "tests/detection/test_detect.py",
        "tests/detection/test_kernels.py",
        "tests/pipelines/test_simulate_pipeline.py",
    ),
    "detection/flagging.py": ("tests/detection/test_detect.py", "tests/detection/test_event_end.py"),
    "detection/stream.py": ("tests/detection/test_kernels.py",),  # through the command or the study that uses it
    "detection/windows.py": (
        "tests/outputs/test_mcap.py",
        "tests/detection/test_detect.py",
        "tests/detection/test_event_end.py",
    ),
    "ensemble/__init__.py": PACKAGE,
    "ensemble/engine.py": (
        "tests/test_interrupts.py",
        "tests/ensemble/test_ensemble.py",
        "tests/test_api_is_the_command.py",
    ),
    "ensemble/sampling.py": (
        "tests/numerics/test_integrate.py",
        "tests/analysis/test_montecarlo.py",
        "tests/pipelines/test_ensemble_budget.py",
    ),
    "ensemble/statistics.py": ("tests/analysis/test_montecarlo.py",),
    "models/__init__.py": PACKAGE,
    "models/arrays.py": TYPES,
    "models/magnetics/__init__.py": PACKAGE,
    "models/magnetics/dipole.py": ("tests/models/test_magnetics_dipole.py",),
    "models/magnetics/hysteresis.py": ("tests/models/test_magnetics_hysteresis.py",),
    "models/magnetics/layout.py": ("tests/models/test_magnetics_layout.py",),
    "models/magnetics/materials.py": (
        "tests/models/test_magnetics_hysteresis.py",
        "tests/config/test_schema_magnetic.py",
    ),
    "models/magnetics/rod.py": ("tests/models/test_magnetics_rod.py",),
    "models/atmosphere/__init__.py": (
        "tests/models/test_decay.py",
        "tests/config/test_config.py",
        "tests/models/test_resonance.py",
    ),
    "models/atmosphere/exponential.py": (
        "tests/models/test_atmosphere.py",
    ),  # through the command or the study that uses it
    "models/atmosphere/nrlmsis.py": (
        "tests/models/test_atmosphere.py",
    ),  # through the command or the study that uses it
    "models/atmosphere/orbit_density.py": ("tests/models/test_orbit_density.py", "tests/models/test_decay.py"),
    "models/atmosphere/ranges.py": (
        "tests/models/test_atmosphere.py",
    ),  # through the command or the study that uses it
    "models/atmosphere/table.py": ("tests/models/test_atmosphere.py",),  # through the command or the study that uses it
    "models/atmosphere/ussa76.py": (
        "tests/models/test_atmosphere.py",
    ),  # through the command or the study that uses it
    "models/control_laws/__init__.py": PACKAGE,
    "models/control_laws/avoidance.py": ("tests/models/test_avoidance.py", "tests/analysis/test_avoidance_loop.py"),
    "models/control_laws/bang_bang.py": (
        "tests/models/test_bang_bang.py",
        "tests/models/test_pitch_bang_bang.py",
        "tests/analysis/test_reorient.py",
    ),
    "models/control_laws/bdot.py": (
        "tests/analysis/test_bdot.py",
        "tests/models/test_igrf.py",
        "tests/models/test_control_laws.py",
    ),
    "models/control_laws/layout.py": ("tests/models/test_control_laws.py",),
    "models/control_laws/passive.py": ("tests/analysis/test_damping.py",),
    "models/control_laws/pitch_bang_bang.py": (
        "tests/models/test_pitch_bang_bang.py",
        "tests/models/test_control_laws.py",
        "tests/analysis/test_reorient_spatial.py",
    ),
    "models/control_laws/pitch_table.py": (
        "tests/models/test_pitch_table.py",
        "tests/models/test_control_laws.py",
        "tests/analysis/test_reorient_spatial.py",
    ),
    "models/control_laws/registry.py": ("tests/models/test_control_laws.py", "tests/analysis/test_damp_studies.py"),
    "models/control_laws/relay.py": ("tests/analysis/test_relay.py", "tests/numerics/test_switched.py"),
    "models/control_laws/relay_linearised.py": ("tests/analysis/test_relay.py", "tests/numerics/test_switched.py"),
    "models/dynamics_inputs.py": (
        "tests/test_basilisk.py",
        "tests/analysis/test_bdot.py",
        "tests/models/test_dynamics.py",
    ),
    "models/magnetic_field.py": ("tests/models/test_igrf.py", "tests/analysis/test_bdot.py"),
    "models/planar.py": (
        "tests/analysis/test_planar.py",
        "tests/models/test_bang_bang.py",
        "tests/numerics/test_switched.py",
    ),
    "models/reorient/__init__.py": (
        "tests/analysis/test_reorient.py",
        "tests/models/test_pitch_bang_bang.py",
        "tests/analysis/test_reorient_spatial.py",
    ),
    "models/reorient/inverse_dynamics.py": (
        "tests/analysis/test_reorient.py",
        "tests/analysis/test_reorient_spatial.py",
    ),
    "models/reorient/min_energy.py": ("tests/analysis/test_reorient.py",),
    "models/reorient/time_optimal.py": ("tests/analysis/test_reorient.py", "tests/models/test_pitch_bang_bang.py"),
    "models/torques.py": ("tests/models/test_dynamics.py",),
    "numerics/__init__.py": PACKAGE,
    "numerics/dop853_loop.py": ("tests/numerics/test_integrate.py",),  # through the command or the study that uses it
    "numerics/ivp.py": ("tests/numerics/test_integrate.py", "tests/analysis/test_simulate_run.py"),
    "numerics/scipy_reference.py": ("tests/numerics/test_integrate.py",),
    "numerics/switched_run.py": ("tests/numerics/test_switched.py",),  # through the command or the study that uses it
    "outputs/__init__.py": PACKAGE,
    "outputs/charts/__init__.py": PACKAGE,
    "outputs/charts/atlas.py": ("tests/outputs/test_charts.py",),
    "outputs/charts/budget.py": ("tests/pipelines/test_budget.py",),
    "outputs/charts/rods.py": ("tests/outputs/test_rods.py",),
    "outputs/charts/lifetime.py": ("tests/cli/test_lifetime_cli.py",),  # through the command's --plot
    "outputs/charts/critical.py": (
        "tests/test_api.py",
        "tests/outputs/test_charts.py",
        "tests/analysis/test_verdicts.py",
    ),
    "outputs/charts/explore.py": ("tests/outputs/test_explore_chart.py", "tests/pipelines/test_explore.py"),
    "outputs/charts/figures.py": (
        "tests/test_api.py",
        "tests/analysis/test_verdicts.py",
        "tests/outputs/test_explore_chart.py",
    ),
    "outputs/charts/monitor.py": ("tests/analysis/test_monitor_guards.py", "tests/outputs/test_charts.py"),
    "outputs/charts/montecarlo.py": ("tests/test_api.py", "tests/outputs/test_charts.py"),
    "outputs/charts/planar.py": ("tests/analysis/test_verdicts.py",),
    "outputs/charts/reorient_flight.py": (
        "tests/analysis/test_reorient_spatial.py",
    ),  # through the command or the study that uses it
    "outputs/charts/reorient_plan.py": (
        "tests/outputs/test_charts.py",
    ),  # through the command or the study that uses it
    "outputs/charts/simulate.py": ("tests/pipelines/test_simulate_pipeline.py", "tests/outputs/test_charts.py"),
    "outputs/charts/style.py": ("tests/outputs/test_charts.py",),
    "outputs/files.py": ("tests/outputs/test_exports.py", "tests/pipelines/test_runs_and_inputs.py"),
    "outputs/mcap/__init__.py": PACKAGE,
    "outputs/mcap/control.py": (
        "tests/outputs/test_mcap.py",
        "tests/outputs/test_mcap_integrity.py",
        "tests/pipelines/test_damp_pipeline.py",
    ),
    "outputs/mcap/provenance.py": ("tests/analysis/test_monitor_guards.py",),
    "outputs/mcap/records.py": ("tests/outputs/test_mcap_integrity.py",),
    "outputs/mcap/reorient_flight.py": ("tests/outputs/test_mcap.py", "tests/outputs/test_mcap_integrity.py"),
    "outputs/mcap/scene.py": ("tests/outputs/test_mcap.py", "tests/outputs/test_mcap_integrity.py"),
    "outputs/mcap/simulate.py": (
        "tests/pipelines/test_simulate_workers.py",
        "tests/outputs/test_mcap.py",
        "tests/analysis/test_monitor_trend.py",
    ),
    "outputs/mcap/writer.py": (
        "tests/outputs/test_mcap.py",
        "tests/analysis/test_verdicts.py",
        "tests/outputs/test_mcap_integrity.py",
    ),
    "outputs/reports/__init__.py": PACKAGE,
    "outputs/reports/atlas.py": ("tests/analysis/test_atlas_signature.py",),
    "outputs/reports/atmosphere_label.py": (
        "tests/cli/test_cli_foundation.py",
    ),  # through the command or the study that uses it
    "outputs/reports/lifetime.py": ("tests/cli/test_lifetime_cli.py",),  # text, CSV, JSON through the command
    "outputs/reports/check.py": (
        "tests/cli/test_check_verdict_matrix.py",
        "tests/cli/test_check_ci.py",
    ),  # through the command or the study that uses it
    "outputs/reports/check_advice.py": (
        "tests/analysis/test_check_advice.py",
        "tests/analysis/test_check_advice_followed.py",
    ),  # through the command or the study that uses it
    "outputs/reports/control.py": ("tests/analysis/test_relay.py", "tests/analysis/test_planar.py"),
    "outputs/reports/history_csv.py": ("tests/outputs/test_exports.py",),
    "outputs/reports/inspect.py": (
        "tests/cli/test_cli_foundation.py",
    ),  # through the command or the study that uses it
    "outputs/reports/monitor.py": (
        "tests/analysis/test_monitor_guards.py",
    ),  # through the command or the study that uses it
    "outputs/reports/explore.py": ("tests/pipelines/test_explore.py",),
    "outputs/reports/montecarlo.py": ("tests/outputs/test_exports.py", "tests/pipelines/test_runs_and_inputs.py"),
    "outputs/reports/outcome_csv.py": ("tests/pipelines/test_runs_and_inputs.py",),
    "outputs/reports/reorient_flight.py": (
        "tests/analysis/test_reorient_spatial.py",
    ),  # through the command or the study that uses it
    "outputs/reports/simulate.py": (
        "tests/pipelines/test_simulate_pipeline.py",
    ),  # through the command or the study that uses it
    "outputs/reports/budget.py": ("tests/pipelines/test_budget.py", "tests/test_api_is_the_command.py"),
    "outputs/reports/tables.py": ("tests/analysis/test_reorient_turns.py",),
    "outputs/reports/verdict.py": ("tests/analysis/test_verdict.py", "tests/analysis/test_monitor_guards.py"),
    "pipelines/__init__.py": ("tests/test_layering.py", "tests/test_provenance.py", "tests/analysis/test_verdicts.py"),
    "pipelines/atlas.py": ("tests/test_api_is_the_command.py",),
    "pipelines/check.py": ("tests/test_api_is_the_command.py", "tests/pipelines/test_command_pipelines.py"),
    "pipelines/console.py": (
        "tests/test_provenance.py",
        "tests/test_api_is_the_command.py",
        "tests/pipelines/test_command_pipelines.py",
    ),
    "pipelines/lifetime.py": ("tests/cli/test_lifetime_cli.py", "tests/cli/test_exit_codes.py"),
    "pipelines/critical.py": ("tests/test_api_is_the_command.py", "tests/pipelines/test_command_pipelines.py"),
    "pipelines/damp.py": (
        "tests/pipelines/test_damp_pipeline.py",
        "tests/analysis/test_verdicts.py",
        "tests/test_api_is_the_command.py",
    ),
    "pipelines/ensemble_run.py": (
        "tests/analysis/test_montecarlo.py",
        "tests/analysis/test_atlas.py",
    ),  # through the command or the study that uses it
    "pipelines/inspect.py": ("tests/test_api_is_the_command.py",),
    "pipelines/monitor.py": ("tests/test_api_is_the_command.py", "tests/pipelines/test_command_pipelines.py"),
    "pipelines/montecarlo.py": ("tests/test_api_is_the_command.py",),
    "pipelines/planar.py": ("tests/test_provenance.py", "tests/test_api_is_the_command.py"),
    "pipelines/reorient.py": (
        "tests/test_provenance.py",
        "tests/test_api_is_the_command.py",
        "tests/pipelines/test_command_pipelines.py",
    ),
    "pipelines/run_budget.py": ("tests/pipelines/test_ensemble_budget.py",),
    "pipelines/run_set.py": ("tests/pipelines/test_run_ownership.py",),
    "pipelines/run_store.py": (
        "tests/analysis/test_montecarlo.py",
        "tests/pipelines/test_runs_and_inputs.py",
    ),  # through the command or the study that uses it
    "pipelines/simulate.py": (
        "tests/pipelines/test_simulate_workers.py",
        "tests/test_provenance.py",
        "tests/test_api_is_the_command.py",
    ),
    "pipelines/staged.py": ("tests/analysis/test_verdicts.py",),
    "pipelines/workers/__init__.py": PACKAGE,
    "pipelines/workers/chart_worker.py": ("tests/pipelines/test_simulate_workers.py",),
    "pipelines/workers/forked.py": ("tests/pipelines/test_simulate_workers.py",),
    "pipelines/workers/mcap_process.py": ("tests/pipelines/test_simulate_workers.py",),
    "tle_history.py": ("tests/analysis/test_monitor_tle_history.py",),
    "atlas_file.py": ("tests/analysis/test_lifetime_atlas.py",),
    "analysis/timeline_atlas.py": ("tests/analysis/test_lifetime_atlas.py",),
    "analysis/timeline.py": ("tests/analysis/test_lifetime.py", "tests/analysis/test_lifetime_atlas.py"),
    "models/jit.py": ("tests/models/test_jit_cache.py",),
    "telemetry.py": (
        "tests/outputs/test_charts.py",
        "tests/analysis/test_monitor.py",
        "tests/outputs/test_mcap_control.py",
    ),
    "telemetry_mcap.py": (
        "tests/analysis/test_monitor_guards.py",
        "tests/outputs/test_mcap_integrity.py",
    ),  # through the command or the study that uses it
    "units.py": (
        "tests/analysis/test_check.py",
        "tests/models/test_resonance.py",
        "tests/analysis/test_damp_studies.py",
    ),
}


def _mirror(rel: str) -> Path:
    *folders, name = rel[:-3].split("/")
    return ROOT.joinpath("tests", *folders, f"test_{name}.py")


def test_every_module_has_its_test_module_or_an_entry():
    missing = []
    for path in sorted(PKG.rglob("*.py")):
        rel = path.relative_to(PKG).as_posix()
        if not _mirror(rel).is_file() and rel not in COVERED_BY:
            missing.append(rel)
    assert not missing, f"no tests/<folder>/test_<module>.py and no entry in COVERED_BY: {missing}"


def test_the_entries_are_true():
    for rel, covered in COVERED_BY.items():
        assert (PKG / rel).is_file(), f"{rel}: no such module (remove its entry)"
        assert not _mirror(rel).is_file(), f"{rel} has its own test module now: remove its entry"
        if isinstance(covered, tuple):
            assert covered, rel
            for test in covered:
                assert (ROOT / test).is_file(), f"{rel}: {test} does not exist"
