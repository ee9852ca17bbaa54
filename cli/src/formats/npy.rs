//! The `.npy` array format (NumPy's format.py, versions 1 to 3): the header, and the values
//! that follow it read one by one in any supported dtype.

use std::io::{self, Read};

/// The longest header read. NumPy itself refuses headers over 10 000 bytes by default.
const MAX_HEADER: usize = 1 << 16;

/// The element type of an array.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DType {
    pub kind: Kind,
    /// Bytes per element.
    pub size: usize,
    pub big_endian: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Float,
    Int,
    UInt,
}

impl DType {
    pub const F32: DType = DType { kind: Kind::Float, size: 4, big_endian: false };
    pub const I32: DType = DType { kind: Kind::Int, size: 4, big_endian: false };
    pub const I64: DType = DType { kind: Kind::Int, size: 8, big_endian: false };

    /// Parses a `descr` such as `<f4`, `|u1` or `>i8`.
    fn parse(descr: &str) -> Option<DType> {
        let bytes = descr.as_bytes();
        let big_endian = match bytes.first()? {
            b'<' | b'|' | b'=' => false,
            b'>' => true,
            _ => return None,
        };
        let kind = match bytes.get(1)? {
            b'f' => Kind::Float,
            b'i' => Kind::Int,
            b'u' => Kind::UInt,
            _ => return None,
        };
        let size: usize = descr.get(2..)?.parse().ok()?;
        let supported = match kind {
            Kind::Float => matches!(size, 4 | 8),
            Kind::Int | Kind::UInt => matches!(size, 1 | 2 | 4 | 8),
        };
        supported.then_some(DType { kind, size, big_endian })
    }

    /// The `descr` NumPy writes for this type.
    pub fn descr(&self) -> String {
        let order = if self.size == 1 {
            '|'
        } else if self.big_endian {
            '>'
        } else {
            '<'
        };
        let kind = match self.kind {
            Kind::Float => 'f',
            Kind::Int => 'i',
            Kind::UInt => 'u',
        };
        format!("{order}{kind}{}", self.size)
    }

    /// One element's bytes as f64 (integers of up to 53 bits are exact).
    fn to_f64(self, bytes: &[u8]) -> f64 {
        let mut b = [0u8; 8];
        b[..self.size].copy_from_slice(bytes);
        if self.big_endian {
            b[..self.size].reverse();
        }
        match (self.kind, self.size) {
            (Kind::Float, 4) => f32::from_le_bytes(b[..4].try_into().unwrap()) as f64,
            (Kind::Float, _) => f64::from_le_bytes(b),
            _ => self.to_i128(bytes) as f64,
        }
    }

    /// One integer element's bytes, sign-extended.
    fn to_i128(self, bytes: &[u8]) -> i128 {
        let mut b = [0u8; 8];
        b[..self.size].copy_from_slice(bytes);
        if self.big_endian {
            b[..self.size].reverse();
        }
        let unsigned = u64::from_le_bytes(b);
        match self.kind {
            Kind::Int => {
                let shift = 64 - 8 * self.size as u32;
                (((unsigned << shift) as i64) >> shift) as i128
            }
            _ => unsigned as i128,
        }
    }
}

/// What an `.npy` header says.
#[derive(Debug, PartialEq, Eq)]
pub struct Header {
    pub dtype: DType,
    pub fortran_order: bool,
    pub shape: Vec<u64>,
}

/// A read that ends early is `cut_short`; any other failure is the reader's own (compressed
/// data that does not inflate, a disk error), said as it is.
fn short(e: io::Error, cut_short: &str) -> String {
    if e.kind() == io::ErrorKind::UnexpectedEof { cut_short.to_string() } else { e.to_string() }
}

/// Reads the magic, version and header dictionary. Errors say what is wrong, without a file name.
pub fn read_header(r: &mut dyn Read) -> Result<Header, String> {
    let mut magic = [0u8; 8];
    r.read_exact(&mut magic).map_err(|e| short(e, "it is not an .npy array (too short)"))?;
    if &magic[..6] != b"\x93NUMPY" {
        return Err("it is not an .npy array (no \\x93NUMPY magic)".to_string());
    }
    let len = match magic[6] {
        1 => {
            let mut b = [0u8; 2];
            r.read_exact(&mut b).map_err(|e| short(e, "its header is cut short"))?;
            u16::from_le_bytes(b) as usize
        }
        2 | 3 => {
            let mut b = [0u8; 4];
            r.read_exact(&mut b).map_err(|e| short(e, "its header is cut short"))?;
            u32::from_le_bytes(b) as usize
        }
        v => return Err(format!("its .npy format version {v} is not one NumPy writes (1, 2 or 3)")),
    };
    if len > MAX_HEADER {
        return Err(format!("its header of {len} bytes is longer than {MAX_HEADER}"));
    }
    let mut text = vec![0u8; len];
    r.read_exact(&mut text).map_err(|e| short(e, "its header is cut short"))?;
    let text = String::from_utf8(text).map_err(|_| "its header is not text".to_string())?;
    parse_header(&text)
}

/// Parses `{'descr': '<f4', 'fortran_order': False, 'shape': (3, 2), }`.
pub fn parse_header(text: &str) -> Result<Header, String> {
    let bad = |what: &str| format!("its header `{}` {what}", crate::formats::quote(text.trim()));
    let mut tokens = Tokens { rest: text };
    let (mut descr, mut fortran, mut shape) = (None, None, None);
    tokens.expect('{').ok_or_else(|| bad("is not a dictionary"))?;
    loop {
        if tokens.eat('}') {
            break;
        }
        let key = tokens.string().ok_or_else(|| bad("has a key that is not a string"))?;
        tokens.expect(':').ok_or_else(|| bad("lacks a `:`"))?;
        match key {
            "descr" => {
                let d = tokens.string().ok_or_else(|| bad("has a `descr` that is not a simple type"))?;
                descr = Some(DType::parse(d).ok_or_else(|| {
                    format!(
                        "its dtype `{}` is not supported (floats f4, f8; integers i1-i8, u1-u8)",
                        crate::formats::quote(d)
                    )
                })?);
            }
            "fortran_order" => fortran = Some(tokens.boolean().ok_or_else(|| bad("has no True/False order"))?),
            "shape" => shape = Some(tokens.tuple().ok_or_else(|| bad("has a shape that is not a tuple"))?),
            _ => return Err(bad(&format!("has an unknown key `{}`", crate::formats::quote(key)))),
        }
        if !tokens.eat(',') {
            tokens.expect('}').ok_or_else(|| bad("is not a dictionary"))?;
            break;
        }
    }
    if !tokens.rest.trim().is_empty() {
        return Err(bad("has text after the dictionary"));
    }
    match (descr, fortran, shape) {
        (Some(dtype), Some(fortran_order), Some(shape)) => Ok(Header { dtype, fortran_order, shape }),
        _ => Err(bad("lacks `descr`, `fortran_order` or `shape`")),
    }
}

/// A small tokenizer for the Python literals in a header.
struct Tokens<'a> {
    rest: &'a str,
}

impl<'a> Tokens<'a> {
    fn skip_space(&mut self) {
        self.rest = self.rest.trim_start();
    }
    fn eat(&mut self, c: char) -> bool {
        self.skip_space();
        match self.rest.strip_prefix(c) {
            Some(rest) => {
                self.rest = rest;
                true
            }
            None => false,
        }
    }
    fn expect(&mut self, c: char) -> Option<()> {
        self.eat(c).then_some(())
    }
    fn string(&mut self) -> Option<&'a str> {
        self.skip_space();
        let quote = self.rest.chars().next().filter(|&q| q == '\'' || q == '"')?;
        let end = self.rest[1..].find(quote)? + 1;
        let s = &self.rest[1..end];
        self.rest = &self.rest[end + 1..];
        Some(s)
    }
    fn boolean(&mut self) -> Option<bool> {
        self.skip_space();
        for (word, value) in [("True", true), ("False", false)] {
            if let Some(rest) = self.rest.strip_prefix(word) {
                self.rest = rest;
                return Some(value);
            }
        }
        None
    }
    fn integer(&mut self) -> Option<u64> {
        self.skip_space();
        let end = self.rest.find(|c: char| !c.is_ascii_digit()).unwrap_or(self.rest.len());
        let n = self.rest[..end].parse().ok()?;
        self.rest = &self.rest[end..];
        // Python 2 era files may write long integers as `3L`.
        self.rest = self.rest.strip_prefix('L').unwrap_or(self.rest);
        Some(n)
    }
    fn tuple(&mut self) -> Option<Vec<u64>> {
        self.expect('(')?;
        let mut dims = Vec::new();
        loop {
            if self.eat(')') {
                return Some(dims);
            }
            if dims.len() == 32 {
                return None;
            }
            dims.push(self.integer()?);
            if !self.eat(',') {
                self.expect(')')?;
                return Some(dims);
            }
        }
    }
}

/// The bytes of a version 1 header (version 2 when the dictionary is too long), padded so the
/// data starts on a 64-byte boundary as NumPy does.
pub fn header_bytes(dtype: DType, shape: &[u64]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(u64::to_string).collect();
    let shape = if dims.len() == 1 { format!("({},)", dims[0]) } else { format!("({})", dims.join(", ")) };
    let dict = format!("{{'descr': '{}', 'fortran_order': False, 'shape': {shape}, }}", dtype.descr());
    let (version, prefix) = if dict.len() + 11 < u16::MAX as usize { (1u8, 10) } else { (2u8, 12) };
    let total = (prefix + dict.len() + 1).div_ceil(64) * 64;
    let len = total - prefix;
    let mut out = b"\x93NUMPY".to_vec();
    out.extend_from_slice(&[version, 0]);
    if version == 1 {
        out.extend_from_slice(&(len as u16).to_le_bytes());
    } else {
        out.extend_from_slice(&(len as u32).to_le_bytes());
    }
    out.extend_from_slice(dict.as_bytes());
    out.resize(total - 1, b' ');
    out.push(b'\n');
    out
}

/// Reads elements of `dtype` one at a time from a stream.
pub struct Values<R> {
    inner: R,
    dtype: DType,
}

impl<R: Read> Values<R> {
    pub fn new(inner: R, dtype: DType) -> Self {
        Values { inner, dtype }
    }

    /// The stream, positioned after the last element read.
    pub fn into_inner(self) -> R {
        self.inner
    }

    fn next_bytes(&mut self) -> io::Result<[u8; 8]> {
        let mut b = [0u8; 8];
        self.inner.read_exact(&mut b[..self.dtype.size])?;
        Ok(b)
    }

    /// The next element as f64.
    pub fn next_f64(&mut self) -> io::Result<f64> {
        let b = self.next_bytes()?;
        Ok(self.dtype.to_f64(&b[..self.dtype.size]))
    }

    /// The next integer element (floats are not integers: check the kind first).
    pub fn next_integer(&mut self) -> io::Result<i128> {
        let b = self.next_bytes()?;
        Ok(self.dtype.to_i128(&b[..self.dtype.size]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_numpy_writes_parse() {
        let h = parse_header("{'descr': '<f4', 'fortran_order': False, 'shape': (3, 2), }        \n").unwrap();
        assert_eq!(h, Header { dtype: DType::F32, fortran_order: false, shape: vec![3, 2] });
        let h = parse_header("{'descr': '>u2', 'fortran_order': True, 'shape': (5,)}").unwrap();
        assert_eq!(h.dtype, DType { kind: Kind::UInt, size: 2, big_endian: true });
        assert_eq!(h.shape, vec![5]);
        assert_eq!(
            parse_header("{'descr': '|i1', 'fortran_order': False, 'shape': (), }").unwrap().shape,
            Vec::<u64>::new()
        );
        assert!(parse_header("{'descr': '<c8', 'fortran_order': False, 'shape': (1,)}").unwrap_err().contains("c8"));
        assert!(parse_header("{'descr': [('a', '<f4')], 'fortran_order': False, 'shape': (1,)}").is_err());
        assert!(parse_header("{'descr': '<f4', 'shape': (1,)}").is_err());
    }

    #[test]
    fn written_headers_read_back_and_align_to_64_bytes() {
        for shape in [&[0u64][..], &[7], &[123_456_789, 4]] {
            let bytes = header_bytes(DType::F32, shape);
            assert_eq!(bytes.len() % 64, 0);
            let h = read_header(&mut &bytes[..]).unwrap();
            assert_eq!(h.shape, shape);
            assert_eq!(h.dtype, DType::F32);
        }
    }

    #[test]
    fn integers_of_every_width_and_order_sign_extend() {
        let cases: [(&str, &[u8], i128); 6] = [
            ("|i1", &[0xff], -1),
            ("|u1", &[0xff], 255),
            ("<i2", &[0xfe, 0xff], -2),
            (">i2", &[0xff, 0xfe], -2),
            ("<u4", &[1, 0, 0, 0x80], 0x8000_0001),
            (">i8", &[0, 0, 0, 0, 0, 0, 1, 0], 256),
        ];
        for (descr, bytes, value) in cases {
            let dtype = DType::parse(descr).unwrap();
            assert_eq!(Values::new(bytes, dtype).next_integer().unwrap(), value, "{descr}");
        }
        let be = DType::parse(">f8").unwrap();
        assert_eq!(Values::new(&1.5f64.to_be_bytes()[..], be).next_f64().unwrap(), 1.5);
    }
}
