//! `lstar costs`: the cost functions `--cost` takes, with their units and sources.

use anyhow::Result;
use lstar_terrain::functions::FUNCTIONS;
use serde_json::json;

use crate::cli::CostsArgs;
use crate::exit::Exit;

/// Runs `lstar costs`.
///
/// # Errors
/// None in practice (printing only); the signature matches the other commands.
pub fn run(args: &CostsArgs) -> Result<Exit> {
    if args.json {
        let list: Vec<_> = FUNCTIONS
            .iter()
            .map(|f| {
                json!({
                    "name": f.name,
                    "unit": f.unit,
                    "params": f.params,
                    "summary": f.summary,
                    "source": f.source,
                })
            })
            .collect();
        crate::output::outln!("{}", json!(list));
        return Ok(Exit::Ok);
    }
    let width = FUNCTIONS.iter().map(|f| f.name.len()).max().unwrap_or(0) + 2;
    crate::output::outln!("{:width$}{:11}what (source)", "name", "unit");
    for f in FUNCTIONS {
        crate::output::outln!("{:width$}{:11}{} ({})", f.name, f.unit, f.summary, f.source);
        if !f.params.is_empty() {
            crate::output::outln!("{:width$}{:11}parameters: {}", "", "", f.params);
        }
    }
    crate::output::outln!(
        "\nUse: --cost NAME[:k=v,...], e.g. --cost rwalk:b=7 or --cost table:vf.csv"
    );
    Ok(Exit::Ok)
}
