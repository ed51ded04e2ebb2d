//! A compact, exact encoding of a feature's occurrence record for the checkpoint.
//!
//! The occurrence record is nearly all of the learner's state (a feature keeps up to
//! [`super::LearnerParams::occurrence_cap`] of them, a class up to `feature_cap` features), so
//! it is not written as one JSON object per occurrence. Each feature's record becomes one
//! base64 string of packed little-endian fields, per occurrence:
//!
//! | field | bytes |
//! |---|---|
//! | seq − previous seq (wrapping, LEB128) | 1–10 |
//! | flags: bit 0 a prediction, bit 1 a final azimuth θ_H | 1 |
//! | response, orientation (f64 bits) | 16 |
//! | prediction, if flagged (f64 bits) | 8 |
//! | θ_H, if flagged (f64 bits) | 8 |
//! | μ0 (f64 bits) | 8 |
//!
//! Floats are stored as their bits, so the round trip is exact. The other fields of an
//! [`Occurrence`] (Δθ_f, the offset and its cos/sin) are functions of these and the feature's
//! fold and are recomputed on reading by the very code that computed them when the occurrence
//! was recorded ([`Occurrence::new`]); on the same platform they come back bit for bit.

use std::collections::VecDeque;

use super::feature::Occurrence;

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Standard base64 (RFC 4648, with padding).
pub fn base64_encode(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Inverse of [`base64_encode`]; None for anything that is not canonical padded base64.
pub fn base64_decode(text: &str) -> Option<Vec<u8>> {
    let s = text.as_bytes();
    if !s.len().is_multiple_of(4) {
        return None;
    }
    let value = |c: u8| -> Option<u32> {
        Some(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return None,
        } as u32)
    };
    let mut out = Vec::with_capacity(s.len() / 4 * 3);
    let quads = s.len() / 4;
    for (k, q) in s.chunks(4).enumerate() {
        let pad = q.iter().rev().take_while(|&&c| c == b'=').count();
        if pad > 2 || (pad > 0 && k + 1 != quads) {
            return None;
        }
        let mut n = 0u32;
        for &c in &q[..4 - pad] {
            n = n << 6 | value(c)?;
        }
        n <<= 6 * pad as u32;
        // Non-canonical padding (stray low bits) is refused, so every string has one meaning.
        if pad > 0 && n & ((1 << (8 * pad)) - 1) != 0 {
            return None;
        }
        let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        out.extend_from_slice(&bytes[..3 - pad]);
    }
    Some(out)
}

fn push_varint(out: &mut Vec<u8>, mut v: u64) {
    while v >= 0x80 {
        out.push(v as u8 | 0x80);
        v >>= 7;
    }
    out.push(v as u8);
}

/// Reads packed fields, failing on truncation.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn byte(&mut self) -> Option<u8> {
        let b = *self.bytes.get(self.at)?;
        self.at += 1;
        Some(b)
    }

    fn varint(&mut self) -> Option<u64> {
        let mut v = 0u64;
        for shift in (0..64).step_by(7) {
            let b = self.byte()?;
            let bits = (b & 0x7f) as u64;
            // The tenth byte may carry only the top bit of a u64.
            if shift == 63 && bits > 1 {
                return None;
            }
            v |= bits << shift;
            if b & 0x80 == 0 {
                return Some(v);
            }
        }
        None
    }

    fn f64(&mut self) -> Option<f64> {
        let b = self.bytes.get(self.at..self.at + 8)?;
        self.at += 8;
        Some(f64::from_bits(u64::from_le_bytes(b.try_into().ok()?)))
    }
}

const HAS_PREDICTION: u8 = 1;
const HAS_FINAL: u8 = 2;

/// The occurrence record as one base64 string (see the module documentation).
pub fn encode_occurrences(occ: &VecDeque<Occurrence>) -> String {
    let mut bytes = Vec::with_capacity(occ.len() * 36);
    let mut prev = 0u64;
    for o in occ {
        push_varint(&mut bytes, o.seq.wrapping_sub(prev));
        prev = o.seq;
        let flags = o.prediction.map_or(0, |_| HAS_PREDICTION) | o.final_azimuth.map_or(0, |_| HAS_FINAL);
        bytes.push(flags);
        let mut f = |v: f64| bytes.extend_from_slice(&v.to_bits().to_le_bytes());
        f(o.response);
        f(o.orientation);
        o.prediction.into_iter().chain(o.final_azimuth).for_each(&mut f);
        f(o.mu0);
    }
    base64_encode(&bytes)
}

/// Inverse of [`encode_occurrences`] for a feature of rotational symmetry `fold`; None when
/// the text is not such a record.
pub fn decode_occurrences(text: &str, fold: u32) -> Option<VecDeque<Occurrence>> {
    let bytes = base64_decode(text)?;
    let mut r = Reader { bytes: &bytes, at: 0 };
    let mut out = VecDeque::new();
    let mut prev = 0u64;
    while r.at < bytes.len() {
        let seq = prev.wrapping_add(r.varint()?);
        prev = seq;
        let flags = r.byte()?;
        if flags & !(HAS_PREDICTION | HAS_FINAL) != 0 {
            return None;
        }
        let (response, orientation) = (r.f64()?, r.f64()?);
        let prediction = if flags & HAS_PREDICTION != 0 { Some(r.f64()?) } else { None };
        let final_azimuth = if flags & HAS_FINAL != 0 { Some(r.f64()?) } else { None };
        let mu0 = r.f64()?;
        out.push_back(Occurrence::new(seq, (response, orientation), prediction, (final_azimuth, mu0), fold));
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_the_rfc_vectors_and_refuses_junk() {
        let cases: [(&str, &str); 7] = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, coded) in cases {
            assert_eq!(base64_encode(plain.as_bytes()), coded);
            assert_eq!(base64_decode(coded).unwrap(), plain.as_bytes());
        }
        for junk in ["Zg=", "Z===", "Zg==Zg==", "Zh==", "Zm9v!A==", "Zm8=\n"] {
            assert!(base64_decode(junk).is_none(), "{junk}");
        }
        let all: Vec<u8> = (0..=255).collect();
        assert_eq!(base64_decode(&base64_encode(&all)).unwrap(), all);
    }

    #[test]
    fn varints_round_trip_and_overlong_ones_are_refused() {
        for v in [0, 1, 127, 128, 300, u32::MAX as u64, u64::MAX - 1, u64::MAX] {
            let mut b = Vec::new();
            push_varint(&mut b, v);
            assert_eq!(Reader { bytes: &b, at: 0 }.varint(), Some(v));
        }
        let overlong = [0xff; 10];
        assert_eq!(Reader { bytes: &overlong, at: 0 }.varint(), None);
    }

    #[test]
    fn occurrences_round_trip_bit_for_bit() {
        let mut occ = VecDeque::new();
        let specials = [0.0, -0.0, 1.0, 1e-300, f64::MIN_POSITIVE, 0.1 + 0.2, std::f64::consts::PI];
        for (i, &v) in specials.iter().enumerate() {
            let seq = [0, 1, 2, 130, 20_000, u64::MAX - 1, u64::MAX][i];
            let prediction = (i % 2 == 0).then_some(-v);
            let theta = (i % 3 != 0).then_some(v * 0.5 - 1.0);
            occ.push_back(Occurrence::new(seq, (v, -v + 0.25), prediction, (theta, v.min(1.0)), 3));
        }
        let text = encode_occurrences(&occ);
        let back = decode_occurrences(&text, 3).unwrap();
        assert_eq!(back.len(), occ.len());
        for (a, b) in occ.iter().zip(&back) {
            assert_eq!(format!("{a:?}"), format!("{b:?}"));
            assert_eq!(a, b);
        }
        assert!(decode_occurrences(&text[..text.len() - 4], 3).is_none());
        assert_eq!(decode_occurrences("", 2).unwrap().len(), 0);
    }
}
