//! A zip archive of stored (uncompressed) entries, written front to back with no seeking, so it
//! can go to a pipe. Every entry's size and CRC-32 are known before its data, so local headers
//! carry them (no data descriptors). Sizes and offsets from `zip64_above` bytes on are written
//! in ZIP64 form as APPNOTE 4.3.9 and 4.5.3 say: the 32-bit field holds 0xFFFFFFFF and the
//! ZIP64 extra field the value; the archive ends with ZIP64 end records when its directory needs
//! them. (Python's zipfile, and so numpy.load, reads the fields exactly this way.)

use std::io::{self, Write};

/// Sizes and offsets at or above this go to ZIP64 fields.
pub const ZIP64_ABOVE: u64 = 0xFFFF_FFFF;

struct Entry {
    name: String,
    crc: u32,
    size: u64,
    offset: u64,
}

pub struct StoredZip<'a> {
    out: &'a mut dyn Write,
    written: u64,
    entries: Vec<Entry>,
    zip64_above: u64,
}

/// 1980-01-01 00:00, the earliest DOS date: the archive's bytes do not depend on the clock.
const DOS_TIME: u16 = 0;
const DOS_DATE: u16 = (1 << 5) | 1;

impl<'a> StoredZip<'a> {
    pub fn new(out: &'a mut dyn Write, zip64_above: u64) -> Self {
        StoredZip { out, written: 0, entries: Vec::new(), zip64_above }
    }

    fn put(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.out.write_all(bytes)?;
        self.written += bytes.len() as u64;
        Ok(())
    }

    /// Adds entry `name` of `size` bytes with CRC-32 `crc`; `data` writes exactly those bytes.
    pub fn add(
        &mut self,
        name: &str,
        crc: u32,
        size: u64,
        data: impl FnOnce(&mut dyn Write) -> io::Result<u64>,
    ) -> io::Result<()> {
        let offset = self.written;
        let big = size >= self.zip64_above;
        let mut header = Vec::with_capacity(30 + name.len() + 20);
        header.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        header.extend_from_slice(&(if big { 45u16 } else { 20 }).to_le_bytes());
        header.extend_from_slice(&[0, 0, 0, 0]); // flags, method: stored
        header.extend_from_slice(&DOS_TIME.to_le_bytes());
        header.extend_from_slice(&DOS_DATE.to_le_bytes());
        header.extend_from_slice(&crc.to_le_bytes());
        let short = if big { u32::MAX } else { size as u32 };
        header.extend_from_slice(&short.to_le_bytes()); // compressed
        header.extend_from_slice(&short.to_le_bytes()); // uncompressed
        header.extend_from_slice(&(name.len() as u16).to_le_bytes());
        header.extend_from_slice(&(if big { 20u16 } else { 0 }).to_le_bytes());
        header.extend_from_slice(name.as_bytes());
        if big {
            header.extend_from_slice(&1u16.to_le_bytes());
            header.extend_from_slice(&16u16.to_le_bytes());
            header.extend_from_slice(&size.to_le_bytes()); // uncompressed
            header.extend_from_slice(&size.to_le_bytes()); // compressed
        }
        self.put(&header)?;
        let copied = data(&mut *self.out)?;
        if copied != size {
            return Err(io::Error::other(format!("zip entry {name}: {copied} bytes written, {size} announced")));
        }
        self.written += size;
        self.entries.push(Entry { name: name.to_string(), crc, size, offset });
        Ok(())
    }

    /// Writes the central directory and the end records.
    pub fn finish(mut self) -> io::Result<()> {
        let directory_offset = self.written;
        let mut directory = Vec::new();
        for e in &self.entries {
            let (big_size, big_offset) = (e.size >= self.zip64_above, e.offset >= self.zip64_above);
            let mut extra = Vec::new();
            if big_size {
                extra.extend_from_slice(&e.size.to_le_bytes()); // uncompressed
                extra.extend_from_slice(&e.size.to_le_bytes()); // compressed
            }
            if big_offset {
                extra.extend_from_slice(&e.offset.to_le_bytes());
            }
            let zip64 = !extra.is_empty();
            let version: u16 = if zip64 { 45 } else { 20 };
            directory.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
            directory.extend_from_slice(&version.to_le_bytes()); // made by (MS-DOS)
            directory.extend_from_slice(&version.to_le_bytes()); // needed
            directory.extend_from_slice(&[0, 0, 0, 0]); // flags, method: stored
            directory.extend_from_slice(&DOS_TIME.to_le_bytes());
            directory.extend_from_slice(&DOS_DATE.to_le_bytes());
            directory.extend_from_slice(&e.crc.to_le_bytes());
            let size = if big_size { u32::MAX } else { e.size as u32 };
            directory.extend_from_slice(&size.to_le_bytes());
            directory.extend_from_slice(&size.to_le_bytes());
            directory.extend_from_slice(&(e.name.len() as u16).to_le_bytes());
            directory.extend_from_slice(&(if zip64 { extra.len() as u16 + 4 } else { 0 }).to_le_bytes());
            directory.extend_from_slice(&[0; 10]); // comment length, disk, internal and external attributes
            let offset = if big_offset { u32::MAX } else { e.offset as u32 };
            directory.extend_from_slice(&offset.to_le_bytes());
            directory.extend_from_slice(e.name.as_bytes());
            if zip64 {
                directory.extend_from_slice(&1u16.to_le_bytes());
                directory.extend_from_slice(&(extra.len() as u16).to_le_bytes());
                directory.extend_from_slice(&extra);
            }
        }
        self.put(&directory)?;
        let (count, size) = (self.entries.len() as u64, directory.len() as u64);
        let big = count >= 0xFFFF || size >= self.zip64_above || directory_offset >= self.zip64_above;
        let mut end = Vec::new();
        if big {
            let record_offset = self.written;
            end.extend_from_slice(&0x0606_4b50u32.to_le_bytes());
            end.extend_from_slice(&44u64.to_le_bytes());
            end.extend_from_slice(&45u16.to_le_bytes());
            end.extend_from_slice(&45u16.to_le_bytes());
            end.extend_from_slice(&[0; 8]); // this disk, the directory's disk
            end.extend_from_slice(&count.to_le_bytes());
            end.extend_from_slice(&count.to_le_bytes());
            end.extend_from_slice(&size.to_le_bytes());
            end.extend_from_slice(&directory_offset.to_le_bytes());
            end.extend_from_slice(&0x0706_4b50u32.to_le_bytes());
            end.extend_from_slice(&0u32.to_le_bytes());
            end.extend_from_slice(&record_offset.to_le_bytes());
            end.extend_from_slice(&1u32.to_le_bytes());
        }
        let clamp16 = |v: u64| if big { u16::MAX } else { v as u16 };
        let clamp32 = |v: u64| if big { u32::MAX } else { v as u32 };
        end.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
        end.extend_from_slice(&[0; 4]); // this disk, the directory's disk
        end.extend_from_slice(&clamp16(count).to_le_bytes());
        end.extend_from_slice(&clamp16(count).to_le_bytes());
        end.extend_from_slice(&clamp32(size).to_le_bytes());
        end.extend_from_slice(&clamp32(directory_offset).to_le_bytes());
        end.extend_from_slice(&0u16.to_le_bytes());
        self.put(&end)
    }
}
