//! The readable part of a log that may be unfinished: a process killed hard (SIGKILL, power
//! loss) leaves the header, every chunk closed by a flush and their message indexes, then the
//! chunk being written (a placeholder length, part of its compressed data) and no summary,
//! footer or end magic. [`complete_prefix`] walks the top-level records (opcode, 8-byte length,
//! body) and finds where the last complete one ends, so a reader can take exactly the complete
//! records and still treat damage inside them as an error.

use mcap::MAGIC;
use mcap::records::op;

/// Where the complete records of a log end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Prefix {
    /// Bytes from the start of the file to the end of the last complete top-level record
    /// (the footer's end plus the end magic for a finished file).
    pub end: usize,
    /// Complete chunk records in it.
    pub chunks: u32,
    /// Whether the file is finished: a footer followed by the end magic and nothing else.
    pub finished: bool,
}

impl Prefix {
    /// Bytes after the last complete record (0 for a finished file or one cut at a record
    /// boundary).
    pub fn ignored(&self, len: usize) -> usize {
        len - self.end
    }
}

/// Walk the top-level records of `bytes` (an MCAP file, finished or not). Fails only if the
/// file does not start with the MCAP magic; CRCs and record contents are not checked here.
pub fn complete_prefix(bytes: &[u8]) -> Result<Prefix, String> {
    if !bytes.starts_with(MAGIC) {
        return Err("no MCAP magic at the start of the file".to_string());
    }
    let mut at = MAGIC.len();
    let mut chunks = 0;
    // Opcode (1 byte) and length (u64, little-endian) precede every record's body.
    while let Some(head) = bytes.get(at..at + 9) {
        let opcode = head[0];
        let len = u64::from_le_bytes(head[1..9].try_into().expect("8 bytes"));
        let Some(next) = usize::try_from(len)
            .ok()
            .and_then(|len| (at + 9).checked_add(len))
            .filter(|&next| next <= bytes.len())
        else {
            break;
        };
        at = next;
        match opcode {
            op::CHUNK => chunks += 1,
            op::FOOTER => {
                let finished = bytes.len() == at + MAGIC.len() && bytes[at..].starts_with(MAGIC);
                let end = if finished { bytes.len() } else { at };
                return Ok(Prefix {
                    end,
                    chunks,
                    finished,
                });
            }
            _ => {}
        }
    }
    Ok(Prefix {
        end: at,
        chunks,
        finished: false,
    })
}
