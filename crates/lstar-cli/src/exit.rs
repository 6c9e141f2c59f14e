//! Exit codes, documented in `--help` and README.

/// What the process reports to its caller.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    /// A path was found, or everything checked was valid.
    Ok,
    /// The goal cannot be reached (or the search hit `--max-expansions`).
    NoPath,
    /// Bad input or usage.
    Error,
    /// `scen`: at least one length differs from the benchmark's optimum.
    Mismatch,
    /// Interrupted by Ctrl-C (SIGINT).
    Interrupted,
}

impl Exit {
    /// The numeric code: 0, 1, 2, 3 or 130.
    #[must_use]
    pub fn code(self) -> u8 {
        match self {
            Self::Ok => 0,
            Self::NoPath => 1,
            Self::Error => 2,
            Self::Mismatch => 3,
            Self::Interrupted => 130,
        }
    }
}

/// The text `--help` shows after the options.
pub const EXIT_CODES_HELP: &str = "\
Exit codes:
  0    path found, or everything valid
  1    no path (goal unreachable, or --max-expansions reached)
  2    bad input or usage
  3    scen: a length differs from the benchmark's optimum
  130  interrupted (Ctrl-C); no partial output file is left";

#[cfg(test)]
mod tests {
    use super::Exit;

    #[test]
    fn codes_are_the_documented_ones() {
        let all = [
            Exit::Ok,
            Exit::NoPath,
            Exit::Error,
            Exit::Mismatch,
            Exit::Interrupted,
        ];
        let codes: Vec<u8> = all.iter().map(|e| e.code()).collect();
        assert_eq!(codes, [0, 1, 2, 3, 130]);
        for code in codes {
            assert!(super::EXIT_CODES_HELP.contains(&format!("  {code} ")));
        }
    }
}
