//! Command-line interface: clap definitions and the thin dispatch into the library.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// flexwing: nonlinear aeroelastic simulation and optimal manoeuvres of very flexible wings.
#[derive(Debug, Parser)]
#[command(name = "flexwing", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// The sub-commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Measure kernel and end-to-end speed (see BENCHMARKS.md).
    Bench {
        /// What to measure.
        target: crate::bench::BenchTarget,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
    },
}

/// Run one parsed command; returns the process exit code.
pub fn execute(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Bench { target, json } => {
            let report = crate::bench::run(target)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&report.to_json())?);
            } else {
                print!("{}", report.to_table());
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}
