# Issue 26, item 3: what a faulty sensor costs, and whether Dempster-Shafer with
# reliability discounting recovers what a Bayesian map loses. One and two
# faulty UAVs of each kind (from the first step), on the default scenario, fused
# by DS without and with discounting (the sweep over reliability.discount) and
# by the Bayes-verified map (belief.model bayes, the evaluations ending _bayes);
# both greedies, and AoI-DS-MAPPO under DS (-mappo); 200 seeds a point.
# scripts/channel_report.py pairs every fault with the same fusion without
# faults, and discounting with plain DS under the same fault.
name: faults
description: |
  Faulty sensors against the fusion (issue 26). On `scenarios/default.yaml`, UAV 1 (and, for
  two faults, UAV 2) has from step 1 a sensor (docs/model.md §2, "Faulty sensors") that

  - `false_alarm`: raises false alarms at 0.4·f(d) (four times the nominal 0.1);
  - `dead`: reports only misses;
  - `stuck`: reports only hits;

  and forms its evidence as if honest. Fusions: Dempster–Shafer as the paper (`ds`, the sweep
  value `false`), DS with the ground station's reliability discounting (`true`, docs/model.md
  §3, "Reliability"), and the Bayes-verified map (`_bayes`: a target probability per cell by
  Bayes' rule from the same readings, claims at p ≥ 0.95; it fuses without freshness
  weighting, `features: no_aoi`). Policies: `least-visited` (whose moves read no map, so only
  the fusion's claims differ) under all three; `coverage-greedy` (it steers by m_U, which a
  Bayesian map has not) and AoI-DS-MAPPO (`aoi_ds_mappo.pt`, its inputs are DS masses) under
  the two DS fusions. Seeds 0..199 for every point.
analysis: scripts/channel_report.py
evaluation_figures: false  # the analysis draws the study's figures
evaluations:
  - {id: faults_none_0_ds, scenario: scenarios/default.yaml, set: ["sensor.faults=none"], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_none_0_ds-mappo, scenario: scenarios/default.yaml, set: ["sensor.faults=none"], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_none_0_bayes, scenario: scenarios/default.yaml, set: ["sensor.faults=none", belief.model=bayes, features=no_aoi], seed: 0,
     policies: [least-visited]}
  - {id: faults_false_alarm_1_ds, scenario: scenarios/default.yaml, set: ["sensor.faults=1:false_alarm=0.4"], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_false_alarm_1_ds-mappo, scenario: scenarios/default.yaml, set: ["sensor.faults=1:false_alarm=0.4"], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_false_alarm_1_bayes, scenario: scenarios/default.yaml, set: ["sensor.faults=1:false_alarm=0.4", belief.model=bayes, features=no_aoi], seed: 0,
     policies: [least-visited]}
  - {id: faults_false_alarm_2_ds, scenario: scenarios/default.yaml, set: ["sensor.faults=1:false_alarm=0.4, 2:false_alarm=0.4"], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_false_alarm_2_ds-mappo, scenario: scenarios/default.yaml, set: ["sensor.faults=1:false_alarm=0.4, 2:false_alarm=0.4"], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_false_alarm_2_bayes, scenario: scenarios/default.yaml, set: ["sensor.faults=1:false_alarm=0.4, 2:false_alarm=0.4", belief.model=bayes, features=no_aoi], seed: 0,
     policies: [least-visited]}
  - {id: faults_dead_1_ds, scenario: scenarios/default.yaml, set: ["sensor.faults=1:dead"], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_dead_1_ds-mappo, scenario: scenarios/default.yaml, set: ["sensor.faults=1:dead"], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_dead_1_bayes, scenario: scenarios/default.yaml, set: ["sensor.faults=1:dead", belief.model=bayes, features=no_aoi], seed: 0,
     policies: [least-visited]}
  - {id: faults_dead_2_ds, scenario: scenarios/default.yaml, set: ["sensor.faults=1:dead, 2:dead"], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_dead_2_ds-mappo, scenario: scenarios/default.yaml, set: ["sensor.faults=1:dead, 2:dead"], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_dead_2_bayes, scenario: scenarios/default.yaml, set: ["sensor.faults=1:dead, 2:dead", belief.model=bayes, features=no_aoi], seed: 0,
     policies: [least-visited]}
  - {id: faults_stuck_1_ds, scenario: scenarios/default.yaml, set: ["sensor.faults=1:stuck"], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_stuck_1_ds-mappo, scenario: scenarios/default.yaml, set: ["sensor.faults=1:stuck"], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_stuck_1_bayes, scenario: scenarios/default.yaml, set: ["sensor.faults=1:stuck", belief.model=bayes, features=no_aoi], seed: 0,
     policies: [least-visited]}
  - {id: faults_stuck_2_ds, scenario: scenarios/default.yaml, set: ["sensor.faults=1:stuck, 2:stuck"], seed: 0,
     policies: [least-visited, coverage-greedy], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_stuck_2_ds-mappo, scenario: scenarios/default.yaml, set: ["sensor.faults=1:stuck, 2:stuck"], seed: 0,
     policies: [torch:policies/trained/aoi_ds_mappo.pt], sweep: {key: reliability.discount, values: [false, true]}}
  - {id: faults_stuck_2_bayes, scenario: scenarios/default.yaml, set: ["sensor.faults=1:stuck, 2:stuck", belief.model=bayes, features=no_aoi], seed: 0,
     policies: [least-visited]}
