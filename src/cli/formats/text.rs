//! Numbers as text, fast: floats exactly as Rust's `{}` writes them (the shortest text that
//! reads back to the same f32, never an exponent), which DESIGN.md's CSV contract names.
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
        let (negative, text) = match text.split_first() {
            Some((b'-', rest)) => (true, rest),
            _ => (false, text),
        };
        let (mantissa, exponent) = match text.iter().position(|&b| b == b'e') {
            Some(e) => (&text[..e], parse_exponent(&text[e + 1..])),
            None => (text, 0),
        };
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
        // When v lies exactly halfway between two shortest candidates, zmij and Rust may pick
        // different ones (both read back as v): leave those rare ties to Rust itself.
        if is_halfway(v, digits, point) {
            out.extend_from_slice(v.to_string().as_bytes());
            return;
        }
        if negative {
            out.push(b'-');
        }
        if digits.is_empty() {
            out.push(b'0');
        } else if point <= 0 {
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

/// Whether |v| = (K ± 1/2) 10^p exactly, where K is the integer of `digits` and the decimal
/// point sits after `point` of them, checked in exact integer arithmetic:
/// m 2^e = (2K ± 1) 10^p / 2, with v = m 2^e.
fn is_halfway(v: f32, digits: &[u8], point: i32) -> bool {
    if digits.is_empty() {
        return false;
    }
    let bits = v.to_bits() & 0x7fff_ffff;
    let (exp, frac) = (bits >> 23, bits & 0x7f_ffff);
    let (m, e) = if exp == 0 { (frac as u128, -149) } else { ((frac | 0x80_0000) as u128, exp as i32 - 150) };
    let k = digits.iter().fold(0u128, |acc, &d| acc * 10 + (d - b'0') as u128);
    let p = point - digits.len() as i32;
    // m 2^(e+1) 5^max(-p,0) = (2K ± 1) 2^p' 5^max(p,0), with the common power of two cancelled.
    let (mut twos_left, mut twos_right) = (e + 1, p);
    let common = twos_left.min(twos_right);
    twos_left -= common;
    twos_right -= common;
    let scaled = |base: u128, fives: i32, twos: i32| -> Option<u128> {
        let mut x = base;
        for _ in 0..fives.max(0) {
            x = x.checked_mul(5)?;
        }
        if twos >= 128 || x.leading_zeros() < twos as u32 {
            return None;
        }
        Some(x << twos)
    };
    let Some(left) = scaled(m, -p, twos_left) else { return false };
    [2 * k + 1, 2 * k - 1].iter().any(|&odd| scaled(odd, p, twos_right) == Some(left))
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
