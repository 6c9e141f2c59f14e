//! One module per subcommand.

pub mod bench;
pub mod corridor;
pub mod cost;
pub mod costs;
pub mod demo;
pub mod info;
pub mod path;
pub mod plan;
pub mod replan;
pub mod scen;
pub mod sources;
