//! The binary glTF container (glTF 2.0 §4.4 "GLB File Format Specification"): a 12-byte header
//! (magic `glTF`, version 2, total length), then a JSON chunk padded with spaces and a BIN chunk
//! padded with zeros, each chunk 4-byte aligned and prefixed by its length and type.

/// `glTF` in little-endian.
pub const MAGIC: u32 = 0x4654_6C67;
/// Chunk type of the JSON document.
pub const CHUNK_JSON: u32 = 0x4E4F_534A;
/// Chunk type of the binary buffer.
pub const CHUNK_BIN: u32 = 0x004E_4942;

/// The GLB file of a glTF document and its binary buffer.
pub fn glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let json_len = json.len().next_multiple_of(4);
    let bin_len = bin.len().next_multiple_of(4);
    let total = 12 + 8 + json_len + if bin.is_empty() { 0 } else { 8 + bin_len };
    let mut out = Vec::with_capacity(total);
    for word in [MAGIC, 2, total as u32, json_len as u32, CHUNK_JSON] {
        out.extend(word.to_le_bytes());
    }
    out.extend(json);
    out.resize(20 + json_len, b' ');
    if !bin.is_empty() {
        out.extend((bin_len as u32).to_le_bytes());
        out.extend(CHUNK_BIN.to_le_bytes());
        out.extend(bin);
        out.resize(total, 0);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn word(b: &[u8], at: usize) -> u32 {
        u32::from_le_bytes(b[at..at + 4].try_into().unwrap())
    }

    #[test]
    fn chunks_are_aligned_and_the_header_counts_every_byte() {
        let g = glb(b"{\"a\":1}", &[1, 2, 3, 4, 5]);
        assert_eq!(word(&g, 0), MAGIC);
        assert_eq!(word(&g, 4), 2);
        assert_eq!(word(&g, 8) as usize, g.len());
        assert_eq!((word(&g, 12), word(&g, 16)), (8, CHUNK_JSON));
        assert_eq!(&g[20..28], b"{\"a\":1} ");
        assert_eq!((word(&g, 28), word(&g, 32)), (8, CHUNK_BIN));
        assert_eq!(&g[36..44], &[1, 2, 3, 4, 5, 0, 0, 0]);
        assert_eq!(g.len() % 4, 0);
    }
}
