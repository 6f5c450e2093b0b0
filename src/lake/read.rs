//! The query path: polars lazy scans over the lake, hive partitioning on.

use std::path::Path;

use polars::prelude::*;

use super::{LakeError, Table};

/// A lazy scan of every part of `table` under `out` (`<out>/<table>/**/*.parquet`), with the
/// hive key `study` taken from the directory names (it equals the `study` column).
pub fn scan(out: &Path, table: Table) -> Result<LazyFrame, LakeError> {
    let pattern = format!("{}/{}/**/*.parquet", out.display(), table.name());
    let args = ScanArgsParquet { hive_options: HiveOptions::new_enabled(), ..Default::default() };
    LazyFrame::scan_parquet(PlRefPath::from(pattern.as_str()), args)
        .map_err(|e| LakeError::Polars(e.to_string()))
}

/// Collect a lazy frame, mapping the error.
pub fn collect(lf: LazyFrame) -> Result<DataFrame, LakeError> {
    lf.collect().map_err(|e| LakeError::Polars(e.to_string()))
}
