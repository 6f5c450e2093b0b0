# Analyse the quickstart lake with polars (Python); run from the repository root.
import polars as pl

runs = pl.scan_parquet("results/runs/**/*.parquet", hive_partitioning=True)
metrics = pl.scan_parquet("results/metrics/**/*.parquet", hive_partitioning=True)
ts = pl.scan_parquet("results/timeseries/**/*.parquet", hive_partitioning=True)
# The newest run of each grid point (a lake keeps the results of older solver versions).
params = (
    runs.filter(pl.col("study") == "quickstart")
    .sort("finished_unix_s")
    .unique(subset="sweep_json", keep="last", maintain_order=True)
    .filter(pl.col("status") == "ok")
    .select("task_id", "stiffness_factor", "sideslip")
)

# Table 2 at low resolution: peak side force over the initial lift (%), decay rate (N/s), final roll.
table2 = (
    metrics.join(params, on="task_id")
    .filter(pl.col("name").is_in(["peak_side_force_ratio", "decay_rate_n_per_s", "settled_roll_deg"]))
    .collect()
    .pivot(on="name", index=["stiffness_factor", "sideslip"], values="value")
    .with_columns(peak_side_force_pct=pl.col("peak_side_force_ratio") * 100)
    .drop("peak_side_force_ratio")
    .sort("stiffness_factor", "sideslip")
)
print(table2)
assert table2.height > 0, "no quickstart rows in results/: run the quickstart first"

# Fig. 4 at low resolution: roll angle and side force every second.
every_second = (
    ts.join(params, on="task_id")
    .filter(pl.col("step") % 50 == 0)
    .select("stiffness_factor", "sideslip", "t_s", "roll_deg", "fx_n", "sideslip_velocity_mps")
    .sort("stiffness_factor", "sideslip", "t_s")
    .collect()
)
print(every_second)
