# Every claim the paper makes about the attention critic versus the baseline (twin-Q critic without
# attention), written as a comparison that `python -m replication claims` checks against the runs.
# `text` paraphrases the paper; `where` names the section (and figure) the claim comes from.
#
# Fields
#   measure   how each run (seed) is reduced to one number:
#               mean                   mean of `metric` over the episodes of `window`
#               slope                  least-squares slope of `metric` against the episode number in `window`
#               std_change             std of `metric` over `window` minus its std over `reference_window`
#               episodes_to_threshold  first episode at which the run's binned `metric` (bins of
#                                      stats.bin_episodes) reaches a threshold common to all runs (below)
#               run_total              the run's value of `metric` in the provenance table (needs --runs):
#                                      train_gflop = update_rounds x FLOPs of one update round
#   table     episodes (episodes.parquet, plus the derived column `collision` = any collision),
#             eval (eval.parquet: rows whose evaluation episode lies in the window) or provenance
#   metric    a column of that table
#   window    [first, last] in PAPER episodes (1..paper_episodes, inclusive). A run of n episodes uses
#             episodes floor((first - 1) * n / paper_episodes + 0.5) + 1 .. floor(last * n / paper_episodes + 0.5),
#             so [1, 100] and [101, 300] are the first and last two thirds of a run at any length (smoke runs
#             of 12 episodes: 1-4 and 5-12) and are exactly the paper's episodes at paper scale.
#   direction "attention > baseline" or "baseline > attention" for comparisons of the two variants;
#             "increasing" or "decreasing" (with `variant`) for claims about one variant on its own.
#   how       what is measured and why this reduction, in a sentence.
#
# Verdict rule (also written into claims.md): per claim, the difference of means over seeds
# (attention - baseline; for one-variant claims the mean of the per-seed statistic) with a 95%
# percentile-bootstrap CI, seeds of each variant resampled independently.
#   supported      the CI lies entirely on the claimed side of 0
#   not supported  the point estimate is 0 or on the opposite side (noted "contradicted" when the CI lies
#                  entirely on the opposite side)
#   inconclusive   the point estimate is on the claimed side but the CI includes 0, or a variant has
#                  fewer than 2 seeds
#   not checked    the data the claim needs were not given (run_total without --runs)
paper_episodes: 300
threshold_fraction: 0.5   # episodes_to_threshold: threshold = lo + 0.5 (hi - lo), see claims.md

claims:
  - id: reward_late
    text: In the later stage of training the attention critic earns clearly more reward than the baseline.
    where: "§4.2 (Fig. 3), §4.3"
    measure: mean
    table: episodes
    metric: return
    window: [101, 300]
    direction: attention > baseline
    how: Mean training-episode return over episodes 101-300, per seed.

  - id: reward_late_eval
    text: The same later-stage reward advantage holds for the periodic evaluations (every 20 episodes).
    where: "§4.2 (Fig. 3)"
    measure: mean
    table: eval
    metric: return
    window: [101, 300]
    direction: attention > baseline
    how: Mean deterministic-policy evaluation return over the evaluations at episodes 101-300, per seed.

  - id: reward_early
    text: Early in training the baseline earns more reward than the attention critic.
    where: "§4.2 (Fig. 3), §4.3"
    measure: mean
    table: episodes
    metric: return
    window: [1, 100]
    direction: baseline > attention
    how: Mean training-episode return over episodes 1-100, per seed.

  - id: reward_overall
    text: The attention critic raises the average reward.
    where: "abstract, §5"
    measure: mean
    table: episodes
    metric: return
    window: [1, 300]
    direction: attention > baseline
    how: Mean training-episode return over all episodes, per seed.

  - id: success_rate
    text: The attention critic raises the mission success rate.
    where: "abstract, §4.2"
    measure: mean
    table: episodes
    metric: success
    window: [1, 300]
    direction: attention > baseline
    how: Share of training episodes that end with a UAV at the target, over all episodes, per seed.

  - id: success_rate_eval_late
    text: The success-rate advantage shows in the evaluations of the trained policy.
    where: "abstract, §4.2"
    measure: mean
    table: eval
    metric: success_rate
    window: [101, 300]
    direction: attention > baseline
    how: Mean evaluation success rate over the evaluations at episodes 101-300, per seed.

  - id: steps_all
    text: UAVs trained with the attention critic survive longer, i.e. their episodes last more steps.
    where: "abstract, §4.2 (Fig. 4), §4.3"
    measure: mean
    table: episodes
    metric: steps
    window: [1, 300]
    direction: attention > baseline
    how: Mean steps per training episode over all episodes, per seed (more steps also means more samples).

  - id: steps_early
    text: The longer episodes hold throughout training, already in the first third.
    where: "§4.2 (Fig. 4)"
    measure: mean
    table: episodes
    metric: steps
    window: [1, 100]
    direction: attention > baseline
    how: Mean steps per training episode over episodes 1-100, per seed (the paper says consistently longer).

  - id: coverage
    text: The attention critic widens the area the UAVs explore.
    where: "abstract, §4.3"
    measure: mean
    table: episodes
    metric: coverage
    window: [1, 300]
    direction: attention > baseline
    how: Mean per-episode coverage (share of the world grid visited by any UAV) over all episodes, per seed.

  - id: collisions_late
    text: The baseline keeps colliding in the later stage (a local optimum), the attention critic avoids collisions.
    where: "§4.3"
    measure: mean
    table: episodes
    metric: collision
    window: [101, 300]
    direction: baseline > attention
    how: Share of training episodes over episodes 101-300 that end in any collision, per seed.

  - id: convergence
    text: The attention critic converges faster than the baseline.
    where: "abstract, §4.3, §5"
    measure: episodes_to_threshold
    table: episodes
    metric: return
    window: [1, 300]
    direction: baseline > attention
    how: >-
      Episodes until the run's binned return first reaches a threshold common to all runs (halfway from the
      pooled first-bin mean to the best pooled bin mean); fewer is faster, so the claim is that the baseline
      needs more episodes. A run that never reaches it counts as n + bin episodes (censored).

  - id: compute
    text: The attention critic costs more computation than the baseline.
    where: "§4.3, §5"
    measure: run_total
    table: provenance
    metric: train_gflop
    window: [1, 300]
    direction: attention > baseline
    how: >-
      Floating-point work of the whole run's SAC updates: update rounds (provenance.json) times the FLOPs of
      one update round, counted with torch's FlopCounterMode at the run's sizes. Counted, not timed, so the
      verdict is deterministic; wall-clock times per run are in paper/REPLICATION.md (from the DAG's
      benchmark files) and `python -m replication bench` times one update. The paper's absolute figure
      (about 25 minutes on one desktop CPU) is hardware-bound and not checked.

  - id: reward_trend_attention
    text: After the exploration phase the attention critic's reward trends upward.
    where: "§4.2 (Fig. 3)"
    variant: attention
    measure: slope
    table: episodes
    metric: return
    window: [101, 300]
    direction: increasing
    how: Least-squares slope of training-episode return against episode over episodes 101-300, per seed.

  - id: reward_trend_baseline
    text: After the exploration phase the baseline's reward trends upward too.
    where: "§4.2 (Fig. 3)"
    variant: baseline
    measure: slope
    table: episodes
    metric: return
    window: [101, 300]
    direction: increasing
    how: Least-squares slope of training-episode return against episode over episodes 101-300, per seed.

  - id: reward_settles_attention
    text: The attention critic's reward fluctuates strongly in the first 100 episodes and steadies afterwards.
    where: "§4.2 (Fig. 3)"
    variant: attention
    measure: std_change
    table: episodes
    metric: return
    window: [101, 300]
    reference_window: [1, 100]
    direction: decreasing
    how: Std of training-episode return over episodes 101-300 minus its std over episodes 1-100, per seed.

  - id: reward_settles_baseline
    text: The baseline's reward also fluctuates strongly at first and steadies afterwards.
    where: "§4.2 (Fig. 3)"
    variant: baseline
    measure: std_change
    table: episodes
    metric: return
    window: [101, 300]
    reference_window: [1, 100]
    direction: decreasing
    how: Std of training-episode return over episodes 101-300 minus its std over episodes 1-100, per seed.
