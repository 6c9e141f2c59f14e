//! One module per subcommand.

pub mod bench;
pub mod costs;
pub mod demo;
pub mod info;
pub mod plan;
pub mod scen;
