//! The three head shapes of the paper's Fig. 2. They differ in shape only.

use std::fmt;
use std::str::FromStr;

#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Head {
    Original,
    Vertical,
    Round,
}

impl Head {
    pub const ALL: [Head; 3] = [Head::Original, Head::Vertical, Head::Round];

    pub fn name(self) -> &'static str {
        match self {
            Head::Original => "original",
            Head::Vertical => "vertical",
            Head::Round => "round",
        }
    }
}

impl fmt::Display for Head {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Head {
    type Err = String;
    fn from_str(s: &str) -> Result<Head, String> {
        Head::ALL
            .into_iter()
            .find(|h| h.name() == s)
            .ok_or_else(|| format!("unknown head '{s}'; valid heads: original, vertical, round"))
    }
}
