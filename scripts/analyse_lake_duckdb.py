# Analyse the quickstart lake with DuckDB (Python package); run from the repository root.
# The SQL runs as it is in the duckdb command-line shell too.
import duckdb

# The newest run of each grid point (a lake keeps the results of older solver versions).
duckdb.sql("""
    CREATE VIEW quickstart AS
    SELECT * FROM read_parquet('results/runs/*/*.parquet', hive_partitioning = true)
    WHERE study = 'quickstart'
    QUALIFY row_number() OVER (PARTITION BY sweep_json ORDER BY finished_unix_s DESC) = 1
""")
peak = duckdb.sql("""
    SELECT r.stiffness_factor, r.sideslip, 100 * m.value AS peak_side_force_pct
    FROM read_parquet('results/metrics/*/*.parquet', hive_partitioning = true) m
    JOIN quickstart r USING (task_id)
    WHERE r.status = 'ok' AND m.name = 'peak_side_force_ratio'
    ORDER BY 1, 2
""")
peak.show()
assert len(peak.fetchall()) > 0, "no quickstart rows in results/: run the quickstart first"

duckdb.sql("""
    SELECT r.stiffness_factor, r.sideslip, t.t_s, t.roll_deg, t.fx_n
    FROM read_parquet('results/timeseries/*/*.parquet', hive_partitioning = true) t
    JOIN quickstart r USING (task_id)
    WHERE r.status = 'ok' AND t.step % 50 = 0
    ORDER BY 1, 2, 3
""").show(max_rows=100)
