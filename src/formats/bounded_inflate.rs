//! Inflating data from outside with a hard cap on the output, checked *while* inflating: a
//! decompression bomb (a few KB that expand to gigabytes) stops at the cap instead of filling
//! memory, and a stream that is cut short, corrupt or followed by stray bytes is an error rather
//! than a silent partial result.

use miniz_oxide::inflate::core::{decompress, inflate_flags, DecompressorOxide};
use miniz_oxide::inflate::TINFLStatus;
use std::fmt;

/// How the compressed bytes are framed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Framing {
    /// Bare deflate (RFC 1951), as zip entries hold it.
    Raw,
    /// zlib (RFC 1950): a two-byte header and an Adler-32 checksum of the output, so corruption
    /// is caught even where the deflate stream itself still parses.
    Zlib,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum InflateError {
    /// The output would exceed the cap (bytes).
    TooLarge(usize),
    /// The stream ends before its last block.
    Truncated,
    /// Not a valid stream (bad header, block or checksum).
    Corrupt,
    /// Bytes follow the end of the stream.
    TrailingBytes(usize),
}

impl fmt::Display for InflateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InflateError::TooLarge(cap) => {
                write!(f, "it expands to more than {} KB", cap / 1024)
            }
            InflateError::Truncated => write!(f, "its compressed data is cut short"),
            InflateError::Corrupt => write!(f, "its compressed data is corrupt"),
            InflateError::TrailingBytes(n) => {
                write!(f, "{n} stray bytes follow its compressed data")
            }
        }
    }
}

impl std::error::Error for InflateError {}

/// Inflates `input` into at most `cap` bytes. The output buffer starts small and doubles, never
/// past `cap`, so memory stays proportional to the real output.
pub fn bounded_inflate(
    input: &[u8],
    framing: Framing,
    cap: usize,
) -> Result<Vec<u8>, InflateError> {
    let mut flags = inflate_flags::TINFL_FLAG_USING_NON_WRAPPING_OUTPUT_BUF;
    if framing == Framing::Zlib {
        flags |=
            inflate_flags::TINFL_FLAG_PARSE_ZLIB_HEADER | inflate_flags::TINFL_FLAG_COMPUTE_ADLER32;
    }
    let mut out = vec![0u8; input.len().saturating_mul(4).clamp(64, cap.max(64))];
    let mut decomp = DecompressorOxide::new();
    let mut rest = input;
    let mut written = 0;
    loop {
        let (status, consumed, produced) = decompress(&mut decomp, rest, &mut out, written, flags);
        written += produced;
        rest = rest.get(consumed..).ok_or(InflateError::Corrupt)?;
        match status {
            TINFLStatus::Done => {
                if written > cap {
                    return Err(InflateError::TooLarge(cap));
                }
                if !rest.is_empty() {
                    return Err(InflateError::TrailingBytes(rest.len()));
                }
                out.truncate(written);
                return Ok(out);
            }
            TINFLStatus::HasMoreOutput => {
                if out.len() >= cap {
                    return Err(InflateError::TooLarge(cap));
                }
                let grown = out.len().saturating_mul(2).min(cap);
                out.resize(grown, 0);
            }
            TINFLStatus::NeedsMoreInput | TINFLStatus::FailedCannotMakeProgress => {
                return Err(InflateError::Truncated)
            }
            _ => return Err(InflateError::Corrupt),
        }
    }
}
