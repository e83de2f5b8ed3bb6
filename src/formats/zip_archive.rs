//! Reading a `.zip` archive held in memory: the central directory, then stored or deflated
//! entries, each checked against its CRC-32. Just what the reference app's project files need
//! (it writes them with miniz: deflate, no encryption, no ZIP64); anything else is refused by
//! name. Hand-written on `miniz_oxide` because the `zip` crate brings a dozen crates (time,
//! encryption, bzip2, zstd …) for features a project file never uses.
//!
//! Every size and offset comes from the file, so every one is checked before it is used: an
//! entry can claim no more than the caller's cap, and a deflated entry inflates into exactly the
//! size the directory states or it is an error.

use super::bounded_inflate::{bounded_inflate, Framing, InflateError};
use std::fmt;

const EOCD_SIGNATURE: u32 = 0x0605_4b50;
const CENTRAL_SIGNATURE: u32 = 0x0201_4b50;
const LOCAL_SIGNATURE: u32 = 0x0403_4b50;
const EOCD_LEN: usize = 22;
/// The end record may be followed by a comment of up to 65,535 bytes.
const MAX_EOCD_SEARCH: usize = EOCD_LEN + 0xFFFF;

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ZipError {
    /// No end-of-central-directory record: not a zip, or cut short.
    NotAZip,
    /// A header or directory entry points outside the file or has the wrong signature.
    Damaged(String),
    /// ZIP64, multi-disk or encrypted archives.
    Unsupported(String),
    /// An entry declares more than the caller allows (bytes).
    EntryTooLarge { name: String, size: u64, cap: usize },
    /// The entry's data is damaged.
    Entry { name: String, problem: String },
}

impl fmt::Display for ZipError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ZipError::NotAZip => write!(f, "it is not a zip archive (or it is cut short)"),
            ZipError::Damaged(m) => write!(f, "the zip archive is damaged: {m}"),
            ZipError::Unsupported(m) => {
                write!(f, "the zip archive uses {m}, which is not supported")
            }
            ZipError::EntryTooLarge { name, size, cap } => write!(
                f,
                "\"{name}\" in the zip archive is {} KB, more than the {} KB allowed",
                size / 1024,
                cap / 1024
            ),
            ZipError::Entry { name, problem } => {
                write!(f, "\"{name}\" in the zip archive is damaged: {problem}")
            }
        }
    }
}

impl std::error::Error for ZipError {}

/// One file in the archive, as the central directory describes it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ZipEntry {
    /// The path inside the archive (`/`-separated; lossily decoded if not UTF-8).
    pub name: String,
    method: u16,
    crc32: u32,
    compressed_size: u64,
    /// Uncompressed size (bytes).
    pub size: u64,
    local_offset: u64,
}

/// An archive over borrowed bytes.
#[derive(Debug, Clone)]
pub struct ZipArchive<'a> {
    bytes: &'a [u8],
    entries: Vec<ZipEntry>,
}

fn u16_at(b: &[u8], at: usize) -> Option<u16> {
    let s = b.get(at..at.checked_add(2)?)?;
    Some(u16::from_le_bytes([s[0], s[1]]))
}

fn u32_at(b: &[u8], at: usize) -> Option<u32> {
    let s = b.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
}

fn damaged(m: &str) -> ZipError {
    ZipError::Damaged(m.into())
}

impl<'a> ZipArchive<'a> {
    /// Reads the central directory.
    pub fn new(bytes: &'a [u8]) -> Result<Self, ZipError> {
        if bytes.len() < EOCD_LEN {
            return Err(ZipError::NotAZip);
        }
        let lowest = bytes.len().saturating_sub(MAX_EOCD_SEARCH);
        let eocd = (lowest..=bytes.len() - EOCD_LEN)
            .rev()
            .find(|&i| u32_at(bytes, i) == Some(EOCD_SIGNATURE))
            .ok_or(ZipError::NotAZip)?;
        let field = |off: usize| u16_at(bytes, eocd + off).ok_or(ZipError::NotAZip);
        let (disk, cd_disk, on_disk, total) = (field(4)?, field(6)?, field(8)?, field(10)?);
        let cd_size = u32_at(bytes, eocd + 12).ok_or(ZipError::NotAZip)?;
        let cd_offset = u32_at(bytes, eocd + 16).ok_or(ZipError::NotAZip)?;
        if total == 0xFFFF || cd_size == u32::MAX || cd_offset == u32::MAX {
            return Err(ZipError::Unsupported("ZIP64".into()));
        }
        if disk != 0 || cd_disk != 0 || on_disk != total {
            return Err(ZipError::Unsupported("several disks".into()));
        }
        let cd_start = cd_offset as usize;
        let cd_end = cd_start
            .checked_add(cd_size as usize)
            .filter(|&e| e <= eocd)
            .ok_or_else(|| damaged("its directory lies outside the file"))?;
        let mut entries = Vec::with_capacity(total as usize);
        let mut at = cd_start;
        for _ in 0..total {
            let h =
                |off: usize| u16_at(bytes, at + off).ok_or_else(|| damaged("directory cut short"));
            let w =
                |off: usize| u32_at(bytes, at + off).ok_or_else(|| damaged("directory cut short"));
            if w(0)? != CENTRAL_SIGNATURE {
                return Err(damaged("a directory entry has the wrong signature"));
            }
            let flags = h(8)?;
            let method = h(10)?;
            let crc32 = w(16)?;
            let compressed_size = w(20)?;
            let size = w(24)?;
            let (name_len, extra_len, comment_len) =
                (h(28)? as usize, h(30)? as usize, h(32)? as usize);
            let local_offset = w(42)?;
            if compressed_size == u32::MAX || size == u32::MAX || local_offset == u32::MAX {
                return Err(ZipError::Unsupported("ZIP64".into()));
            }
            let name_at = at + 46;
            let name = bytes
                .get(name_at..name_at + name_len)
                .filter(|_| name_at + name_len <= cd_end)
                .ok_or_else(|| damaged("a file name runs past the directory"))?;
            let name = String::from_utf8_lossy(name).into_owned();
            if flags & 1 != 0 {
                return Err(ZipError::Unsupported(format!("encryption (\"{name}\")")));
            }
            entries.push(ZipEntry {
                name,
                method,
                crc32,
                compressed_size: compressed_size.into(),
                size: size.into(),
                local_offset: local_offset.into(),
            });
            at = name_at + name_len + extra_len + comment_len;
            if at > cd_end {
                return Err(damaged("a directory entry runs past the directory"));
            }
        }
        Ok(ZipArchive { bytes, entries })
    }

    pub fn entries(&self) -> &[ZipEntry] {
        &self.entries
    }

    /// The entry named exactly `name`, if any.
    pub fn find(&self, name: &str) -> Option<&ZipEntry> {
        self.entries.iter().find(|e| e.name == name)
    }

    /// The uncompressed contents of `entry`, refusing entries that declare more than `cap`
    /// bytes.
    pub fn read(&self, entry: &ZipEntry, cap: usize) -> Result<Vec<u8>, ZipError> {
        let problem = |p: String| ZipError::Entry {
            name: entry.name.clone(),
            problem: p,
        };
        if entry.size > cap as u64 {
            return Err(ZipError::EntryTooLarge {
                name: entry.name.clone(),
                size: entry.size,
                cap,
            });
        }
        let at = usize::try_from(entry.local_offset).map_err(|_| damaged("offset too large"))?;
        let header = |off: usize| {
            u16_at(self.bytes, at + off)
                .ok_or_else(|| problem("its header lies outside the file".into()))
        };
        if u32_at(self.bytes, at) != Some(LOCAL_SIGNATURE) {
            return Err(problem("its header has the wrong signature".into()));
        }
        let data_at = at + 30 + header(26)? as usize + header(28)? as usize;
        let data = usize::try_from(entry.compressed_size)
            .ok()
            .and_then(|n| self.bytes.get(data_at..data_at.checked_add(n)?))
            .ok_or_else(|| problem("its data runs past the end of the file".into()))?;
        let size = entry.size as usize;
        let out = match entry.method {
            0 if data.len() == size => data.to_vec(),
            0 => return Err(problem("its stored size does not match".into())),
            8 => bounded_inflate(data, Framing::Raw, size).map_err(|e| match e {
                InflateError::TooLarge(_) => {
                    problem("it inflates to more than its stated size".into())
                }
                e => problem(e.to_string()),
            })?,
            m => {
                return Err(ZipError::Unsupported(format!(
                    "compression method {m} (\"{}\")",
                    entry.name
                )))
            }
        };
        if out.len() != size {
            return Err(problem("it inflates to less than its stated size".into()));
        }
        if crc32fast::hash(&out) != entry.crc32 {
            return Err(problem("its checksum does not match".into()));
        }
        Ok(out)
    }
}
