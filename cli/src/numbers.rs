//! Numbers from flags, read as the user wrote them: a value that f32 cannot hold is refused
//! naming the text given and f32's limit, instead of turning into inf, 0 or a subnormal first
//! (`--miter-limit 1e300` once said "miter limit inf is not...").

/// `text` as an f32: any number f64 reads that f32 holds as a normal number (or 0, inf, NaN,
/// which the flag's own check then judges).
pub fn parse_f32(text: &str) -> Result<f32, String> {
    let v: f64 = text.trim().parse().map_err(|_| format!("`{text}` is not a number"))?;
    if v.is_finite() && v.abs() > f64::from(f32::MAX) {
        return Err(format!("`{text}` is past the largest f32 ({:e})", f32::MAX));
    }
    if v != 0.0 && v.abs() < f64::from(f32::MIN_POSITIVE) {
        return Err(format!("`{text}` is below the smallest normal f32 ({:e})", f32::MIN_POSITIVE));
    }
    Ok(v as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_f32_cannot_hold_are_refused_as_given() {
        assert_eq!(parse_f32("1e300").unwrap_err(), "`1e300` is past the largest f32 (3.4028235e38)");
        assert_eq!(parse_f32("-1e39").unwrap_err(), "`-1e39` is past the largest f32 (3.4028235e38)");
        assert_eq!(parse_f32("1e-40").unwrap_err(), "`1e-40` is below the smallest normal f32 (1.1754944e-38)");
        assert_eq!(parse_f32("x").unwrap_err(), "`x` is not a number");
        assert_eq!(parse_f32("0.25"), Ok(0.25));
        assert_eq!(parse_f32("0"), Ok(0.0));
        assert_eq!(parse_f32("1e38"), Ok(1e38));
        assert!(parse_f32("inf").unwrap().is_infinite() && parse_f32("nan").unwrap().is_nan());
    }
}
