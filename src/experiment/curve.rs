//! The per-episode score curve of a run, stored compactly in batch records: every subtask's
//! scores quantised to 16 bits of its range and run-length encoded, in base64.
//!
//! Encoding of one series: a sequence of `(value: u16, count: u32)` pairs, little-endian, where
//! `value / 65535 × max` is the score (max = the subtask's highest score), repeated `count`
//! times; or, for a series that changes too often for runs to pay (`"rle": false`), one `u16`
//! per episode. Quantisation error ≤ max / 131070 (7.6e-6 of the range).

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD;
use serde::{Deserialize, Serialize};

use crate::engine::ScoreCurve;

/// The encoding's name, recorded with every curve.
pub(crate) const ENCODING: &str = "u16-rle-base64";

/// A run's score curve, as batch records carry it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompactCurve {
    pub encoding: String,
    pub(crate) episodes: usize,
    /// Per subtask: its id, its highest score (the quantisation range) and its encoded series.
    pub(crate) series: Vec<EncodedSeries>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct EncodedSeries {
    pub(crate) subtask: String,
    pub(crate) max: f64,
    /// Run-length pairs (true) or one value per episode (false).
    #[serde(default = "run_length")]
    pub(crate) rle: bool,
    pub(crate) data: String,
}

fn run_length() -> bool {
    true
}

fn quantise(value: f64, max: f64) -> u16 {
    if max <= 0.0 {
        return 0;
    }
    ((value / max).clamp(0.0, 1.0) * 65535.0).round() as u16
}

impl CompactCurve {
    /// Encodes `curve`; `subtasks` gives each subtask's id and highest score.
    pub(crate) fn encode(curve: &ScoreCurve, subtasks: &[(&str, f64)]) -> Self {
        let series = subtasks
            .iter()
            .enumerate()
            .map(|(j, &(id, max))| {
                let mut bytes = Vec::new();
                let mut raw = Vec::new();
                let mut run: Option<(u16, u32)> = None;
                for v in curve.series(j) {
                    let q = quantise(v, max);
                    raw.extend_from_slice(&q.to_le_bytes());
                    run = match run {
                        Some((value, count)) if value == q && count < u32::MAX => Some((value, count + 1)),
                        Some((value, count)) => {
                            bytes.extend_from_slice(&value.to_le_bytes());
                            bytes.extend_from_slice(&count.to_le_bytes());
                            Some((q, 1))
                        }
                        None => Some((q, 1)),
                    };
                }
                if let Some((value, count)) = run {
                    bytes.extend_from_slice(&value.to_le_bytes());
                    bytes.extend_from_slice(&count.to_le_bytes());
                }
                // Whichever is shorter: runs for piecewise-constant curves, values for noisy ones.
                let rle = bytes.len() <= raw.len();
                let data = STANDARD.encode(if rle { bytes } else { raw });
                EncodedSeries { subtask: id.to_string(), max, rle, data }
            })
            .collect();
        Self { encoding: ENCODING.to_string(), episodes: curve.len(), series }
    }

    /// The scores of every subtask, decoded; `None` if the data is not of this encoding.
    pub fn decode(&self) -> Option<Vec<Vec<f64>>> {
        if self.encoding != ENCODING {
            return None;
        }
        self.series
            .iter()
            .map(|s| {
                let bytes = STANDARD.decode(&s.data).ok()?;
                let score = |value: u16| f64::from(value) / 65535.0 * s.max;
                if !s.rle {
                    let out: Vec<f64> =
                        bytes.chunks_exact(2).map(|c| score(u16::from_le_bytes([c[0], c[1]]))).collect();
                    return (bytes.len() % 2 == 0 && out.len() == self.episodes).then_some(out);
                }
                if bytes.len() % 6 != 0 {
                    return None;
                }
                // The counts are checked before anything is allocated: a line of a few bytes
                // may claim billions of episodes.
                let counts = bytes.chunks_exact(6).map(|c| u64::from(u32::from_le_bytes([c[2], c[3], c[4], c[5]])));
                if counts.sum::<u64>() != self.episodes as u64 {
                    return None;
                }
                let mut out = Vec::with_capacity(self.episodes);
                for chunk in bytes.chunks_exact(6) {
                    let value = u16::from_le_bytes([chunk[0], chunk[1]]);
                    let count = u32::from_le_bytes([chunk[2], chunk[3], chunk[4], chunk[5]]);
                    out.extend(std::iter::repeat_n(score(value), count as usize));
                }
                (out.len() == self.episodes).then_some(out)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_curve_survives_encoding_within_the_quantisation_error() {
        let mut curve = ScoreCurve::new(2);
        for e in 0..1000 {
            curve.push(&[(e / 100) as f64 / 10.0, (e % 7) as f64]);
        }
        let compact = CompactCurve::encode(&curve, &[("a", 1.0), ("b", 6.0)]);
        let decoded = compact.decode().unwrap();
        for (j, max) in [(0, 1.0), (1, 6.0)] {
            for (x, y) in curve.series(j).zip(&decoded[j]) {
                assert!((x - y).abs() <= max / 131070.0 + 1e-12, "{x} {y}");
            }
        }
        // A piecewise-constant series is a handful of runs; one that changes every episode is
        // stored as plain values.
        assert!(compact.series[0].rle);
        assert_eq!(STANDARD.decode(&compact.series[0].data).unwrap().len(), 10 * 6);
        assert!(!compact.series[1].rle);
        assert_eq!(STANDARD.decode(&compact.series[1].data).unwrap().len(), 1000 * 2);
    }

    #[test]
    fn a_series_written_without_the_rle_field_is_run_length_coded() {
        let json = r#"{"encoding": "u16-rle-base64", "episodes": 3, "series": [{"subtask": "a", "max": 1.0, "data": "//8DAAAA"}]}"#;
        let c: CompactCurve = serde_json::from_str(json).unwrap();
        assert_eq!(c.decode().unwrap(), vec![vec![1.0, 1.0, 1.0]]);
    }

    #[test]
    fn damaged_data_does_not_decode() {
        let mut c = CompactCurve::encode(&ScoreCurve::new(1), &[("a", 1.0)]);
        c.series[0].data = "AAAA".into();
        assert!(c.decode().is_none());
    }
}
