//! Analyse the quickstart lake from Rust with polars: peak side force and largest roll per
//! task, joined with the swept parameters. Run after the quickstart:
//! `cargo run --release --example analyse_lake`.
use std::path::Path;

use flexwing::lake::Table;
use flexwing::lake::read::{collect, scan};
use polars::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let lake = Path::new("results");
    // The newest run of each grid point (a lake keeps the results of older solver versions).
    let params = scan(lake, Table::Runs)?
        .filter(col("study").eq(lit("quickstart")))
        .sort(["finished_unix_s"], SortMultipleOptions::default())
        .unique_stable_generic(Some(vec![col("sweep_json")]), UniqueKeepStrategy::Last)
        .filter(col("status").eq(lit("ok")))
        .select([col("task_id"), col("stiffness_factor"), col("sideslip")]);
    let table = scan(lake, Table::Metrics)?
        .filter(col("name").eq(lit("peak_side_force_ratio")))
        .select([col("task_id"), (col("value") * lit(100.0)).alias("peak_pct")])
        .join(params, [col("task_id")], [col("task_id")], JoinArgs::new(JoinType::Inner))
        .join(
            scan(lake, Table::Timeseries)?
                .group_by([col("task_id")])
                .agg([col("roll_deg").max().alias("max_roll_deg"), col("t_s").max().alias("end_s")]),
            [col("task_id")],
            [col("task_id")],
            JoinArgs::new(JoinType::Inner),
        )
        .sort(["stiffness_factor", "sideslip"], SortMultipleOptions::default());
    let df = collect(table)?;
    assert!(df.height() > 0, "no quickstart rows in results/: run the quickstart first");
    println!("sigma  sideslip  peak F_X/L0 (%)  max roll (deg)  end (s)");
    let (sigma, slip) = (df.column("stiffness_factor")?.f64()?, df.column("sideslip")?.bool()?);
    let (peak, roll, end) =
        (df.column("peak_pct")?.f64()?, df.column("max_roll_deg")?.f64()?, df.column("end_s")?.f64()?);
    for i in 0..df.height() {
        let f = |c: &Float64Chunked| c.get(i).unwrap_or(f64::NAN);
        println!(
            "{:5.1}  {:8}  {:15.2}  {:14.2}  {:7.2}",
            f(sigma),
            slip.get(i).unwrap_or(false),
            f(peak),
            f(roll),
            f(end)
        );
    }
    Ok(())
}
