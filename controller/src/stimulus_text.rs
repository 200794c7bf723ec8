//! A stimulus on a named field written as text, FIELD:POS[:AMP[:SIGMA]] (`neatfield simulate
//! --stimulus`), with the reference amplitude and width where left out.

use std::str::FromStr;

use crate::stimulus::{Stimulus, DEFAULT_STIMULUS_AMPLITUDE, DEFAULT_STIMULUS_SIGMA};

/// A stimulus and the id of the field it acts on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldStimulus {
    /// The field's id.
    pub field: u32,
    /// The stimulus.
    pub stimulus: Stimulus,
}

/// Why a text is not a FIELD:POS[:AMP[:SIGMA]] stimulus; each message quotes the text.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum StimulusTextError {
    /// Not two to four parts.
    #[error("`{0}` is not FIELD:POS[:AMP[:SIGMA]] (for example 1:10 or 3:30:6:3)")]
    Shape(String),
    /// The field id is not a whole number.
    #[error("field id `{part}` in `{text}` is not a whole number")]
    Field {
        /// The id's part.
        part: String,
        /// The whole text.
        text: String,
    },
    /// A number is not a finite number.
    #[error("{what} `{part}` in `{text}` is not a finite number")]
    Number {
        /// Which number.
        what: &'static str,
        /// Its part.
        part: String,
        /// The whole text.
        text: String,
    },
    /// The width is not positive.
    #[error("sigma in `{0}` must be positive")]
    Sigma(String),
}

impl FromStr for FieldStimulus {
    type Err = StimulusTextError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let parts: Vec<&str> = s.split(':').collect();
        if !(2..=4).contains(&parts.len()) {
            return Err(StimulusTextError::Shape(s.to_string()));
        }
        let field = parts[0]
            .parse::<u32>()
            .map_err(|_| StimulusTextError::Field {
                part: parts[0].to_string(),
                text: s.to_string(),
            })?;
        let number = |i: usize, what: &'static str, default: f64| match parts.get(i) {
            None => Ok(default),
            Some(part) => match part.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(StimulusTextError::Number {
                    what,
                    part: part.to_string(),
                    text: s.to_string(),
                }),
            },
        };
        let stimulus = Stimulus {
            position: number(1, "position", 0.0)?,
            amplitude: number(2, "amplitude", DEFAULT_STIMULUS_AMPLITUDE)?,
            sigma: number(3, "sigma", DEFAULT_STIMULUS_SIGMA)?,
        };
        if stimulus.sigma <= 0.0 {
            return Err(StimulusTextError::Sigma(s.to_string()));
        }
        Ok(FieldStimulus { field, stimulus })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn left_out_parts_take_the_reference_values_and_bad_ones_are_named() {
        let s: FieldStimulus = "3:30".parse().expect("stimulus");
        assert_eq!(s.field, 3);
        assert_eq!(s.stimulus.position, 30.0);
        assert_eq!(s.stimulus.amplitude, DEFAULT_STIMULUS_AMPLITUDE);
        assert_eq!(s.stimulus.sigma, DEFAULT_STIMULUS_SIGMA);
        let s: FieldStimulus = "1:10:4:2".parse().expect("stimulus");
        assert_eq!((s.stimulus.amplitude, s.stimulus.sigma), (4.0, 2.0));
        let error = |text: &str| text.parse::<FieldStimulus>().unwrap_err().to_string();
        assert!(error("1").starts_with("`1` is not FIELD:POS"));
        assert_eq!(
            error("x:10"),
            "field id `x` in `x:10` is not a whole number"
        );
        assert_eq!(
            error("1:inf"),
            "position `inf` in `1:inf` is not a finite number"
        );
        assert_eq!(error("1:10:6:0"), "sigma in `1:10:6:0` must be positive");
    }
}
