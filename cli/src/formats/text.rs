//! Numbers as text, fast: floats exactly as Rust's `{}` writes them (the shortest text that
//! reads back to the same f32, never an exponent), which the CSV contract in docs/FORMATS.md names.
//! zmij finds the shortest digits; they are laid out here without an exponent.

/// Reusable space for formatting.
#[derive(Default)]
pub struct Text {
    floats: zmij::Buffer,
    ints: itoa::Buffer,
}

impl Text {
    /// Appends `v` as `format!("{v}")` would (finite values only; others as `{}` too, slowly).
    pub fn push_f32(&mut self, out: &mut Vec<u8>, v: f32) {
        if !v.is_finite() {
            out.extend_from_slice(v.to_string().as_bytes());
            return;
        }
        let text = self.floats.format_finite(v).as_bytes();
        if !text.contains(&b'e') {
            // Plain text is Rust's layout already, but for a whole number's ".0".
            let body = text.strip_suffix(b".0").unwrap_or(text);
            let p = match body.iter().position(|&b| b == b'.') {
                Some(dot) => -((body.len() - dot - 1) as i32),
                None => body.iter().rev().take_while(|&&d| d == b'0').count() as i32,
            };
            if may_be_halfway(v, p) {
                out.extend_from_slice(v.to_string().as_bytes());
            } else {
                out.extend_from_slice(body);
            }
            return;
        }
        let (negative, text) = match text.split_first() {
            Some((b'-', rest)) => (true, rest),
            _ => (false, text),
        };
        let e = text.iter().position(|&b| b == b'e').expect("has an exponent");
        let (mantissa, exponent) = (&text[..e], parse_exponent(&text[e + 1..]));
        let (int, frac) = match mantissa.iter().position(|&b| b == b'.') {
            Some(dot) => (&mantissa[..dot], &mantissa[dot + 1..]),
            None => (mantissa, &[][..]),
        };
        // The digits d1 d2 .. with the decimal point after `point` of them.
        let mut digits = [0u8; 48];
        let n = int.len() + frac.len();
        digits[..int.len()].copy_from_slice(int);
        digits[int.len()..n].copy_from_slice(frac);
        let mut point = int.len() as i32 + exponent;
        let leading = digits[..n].iter().take_while(|&&d| d == b'0').count();
        point -= leading as i32;
        let digits = &digits[leading..n];
        let digits = &digits[..digits.len() - digits.iter().rev().take_while(|&&d| d == b'0').count()];
        if digits.is_empty() || may_be_halfway(v, point - digits.len() as i32) {
            out.extend_from_slice(v.to_string().as_bytes());
            return;
        }
        if negative {
            out.push(b'-');
        }
        if point <= 0 {
            out.extend_from_slice(b"0.");
            out.extend(std::iter::repeat_n(b'0', (-point) as usize));
            out.extend_from_slice(digits);
        } else if point as usize >= digits.len() {
            out.extend_from_slice(digits);
            out.extend(std::iter::repeat_n(b'0', point as usize - digits.len()));
        } else {
            out.extend_from_slice(&digits[..point as usize]);
            out.push(b'.');
            out.extend_from_slice(&digits[point as usize..]);
        }
    }

    /// Appends an integer.
    pub fn push_int(&mut self, out: &mut Vec<u8>, v: impl itoa::Integer) {
        out.extend_from_slice(self.ints.format(v).as_bytes());
    }
}

/// Whether v could lie exactly halfway between two shortest texts whose last digit has the
/// place value 10^p, where zmij and Rust may choose differently (both read back as v): those
/// rare values are left to Rust's own formatter. Halfway means |v| = (2K ± 1) 10^p / 2. With
/// v = m 2^e and m odd, v's exact decimal has -e fraction digits (the last a 5) when e < 0, and
/// is a whole number with 2-adic valuation e when e >= 0; the halfway value has 1 - p fraction
/// digits when p <= 0, and valuation p - 1 when p >= 1. So a tie needs -e = 1 - p or e = p - 1.
fn may_be_halfway(v: f32, p: i32) -> bool {
    let bits = v.to_bits() & 0x7fff_ffff;
    let (exp, frac) = (bits >> 23, bits & 0x7f_ffff);
    let (m, e) = if exp == 0 { (frac, -149) } else { (frac | 0x80_0000, exp as i32 - 150) };
    if m == 0 {
        return false;
    }
    let e = e + m.trailing_zeros() as i32;
    if e < 0 { -e == 1 - p } else { p == e + 1 }
}

fn parse_exponent(text: &[u8]) -> i32 {
    let (negative, digits) = match text.split_first() {
        Some((b'-', rest)) => (true, rest),
        Some((b'+', rest)) => (false, rest),
        _ => (false, text),
    };
    let magnitude = digits.iter().fold(0i32, |acc, &d| acc * 10 + (d - b'0') as i32);
    if negative { -magnitude } else { magnitude }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(v: f32) -> String {
        let mut out = Vec::new();
        Text::default().push_f32(&mut out, v);
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn floats_read_as_rusts_display() {
        let special = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            100.0,
            1e20,
            1e-7,
            1.5e-7,
            0.001,
            123.456,
            f32::MAX,
            f32::MIN,
            f32::MIN_POSITIVE,
            f32::EPSILON,
            1e-45,
            16777216.0,
            16777217.0,
            0.1,
            0.3,
            2.5e38,
            1e10,
            12345678.0,
            // Exactly halfway between two shortest texts (3065919.2 and 3065919.3).
            f32::from_bits(0x4a3b20fd),
        ];
        for v in special {
            assert_eq!(text(v), format!("{v}"), "{v:e}");
        }
        assert_eq!(text(f32::INFINITY), "inf");
    }

    #[test]
    fn floats_of_a_million_random_bit_patterns_read_as_rusts_display() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut buffer = Text::default();
        let mut out = Vec::new();
        for _ in 0..1_000_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let v = f32::from_bits(state as u32);
            if v.is_finite() {
                out.clear();
                buffer.push_f32(&mut out, v);
                assert_eq!(std::str::from_utf8(&out).unwrap(), format!("{v}"), "bits {:#x}", v.to_bits());
            }
        }
    }

    #[test]
    #[ignore = "all 2^32 bit patterns: minutes; run with `cargo test --release --bin cardinal-tess -- --ignored`"]
    fn floats_of_every_bit_pattern_read_as_rusts_display() {
        use rayon::prelude::*;
        (0..=u16::MAX).into_par_iter().for_each(|high| {
            let (mut buffer, mut out, mut expected) = (Text::default(), Vec::new(), String::new());
            for low in 0..=u16::MAX {
                let v = f32::from_bits((high as u32) << 16 | low as u32);
                if v.is_finite() {
                    out.clear();
                    buffer.push_f32(&mut out, v);
                    expected.clear();
                    std::fmt::Write::write_fmt(&mut expected, format_args!("{v}")).unwrap();
                    assert_eq!(std::str::from_utf8(&out).unwrap(), expected, "bits {:#x}", v.to_bits());
                }
            }
        });
    }
}
