//! Message payloads as JSON text, written into a reused buffer (no allocation per message).
//!
//! Floats are written with ryu's shortest round-trip form, so a reader with
//! `float_roundtrip` (serde_json) or Python's `json` gets the exact f64 back; non-finite
//! values are written as `null`. Times are `{"sec", "nsec"}` objects from the integer
//! nanosecond clock.

/// A JSON writer's reusable storage: the text, the nesting stack and the memo of
/// formatted numbers.
#[derive(Default)]
pub struct Buffer {
    /// The text of the last message (UTF-8).
    pub text: Vec<u8>,
    stack: Vec<bool>,
    memo: Memo,
}

/// Entries of the number memo (a power of two).
const MEMO_SIZE: usize = 512;

/// A direct-mapped memo of ryu's text by the f64's bits.
///
/// A tick's typed topics repeat the values `/signals` has just written, and many columns
/// (targets, flags, a resting body's coordinates) keep their value from tick to tick; ryu
/// was the largest single cost of recording (13 % of a recorded run's instructions). A hit
/// copies the stored text, a miss formats and overwrites the slot: the output is the same
/// text either way, so the memo cannot change a file's bytes.
struct Memo {
    slots: Vec<Slot>,
}

#[derive(Clone, Copy)]
struct Slot {
    bits: u64,
    len: u8,
    text: [u8; 24],
}

impl Default for Memo {
    fn default() -> Memo {
        // Empty slots hold the bits of a NaN: only finite numbers are memoized, so no value
        // ever matches an empty slot.
        Memo {
            slots: vec![
                Slot {
                    bits: u64::MAX,
                    len: 0,
                    text: [0; 24],
                };
                MEMO_SIZE
            ],
        }
    }
}

impl Memo {
    /// Appends the shortest round-trip text of finite `v` to `out`.
    fn push(&mut self, ryu: &mut ryu::Buffer, v: f64, out: &mut Vec<u8>) {
        let bits = v.to_bits();
        let i = (bits.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> (64 - MEMO_SIZE.trailing_zeros())) as usize;
        let slot = &mut self.slots[i];
        if slot.bits != bits {
            let s = ryu.format_finite(v);
            // ryu's longest f64 text is 24 bytes ("-2.2250738585072014e-308").
            slot.text[..s.len()].copy_from_slice(s.as_bytes());
            slot.len = s.len() as u8;
            slot.bits = bits;
        }
        out.extend_from_slice(&slot.text[..slot.len as usize]);
    }
}

/// A JSON writer over a [`Buffer`].
pub struct Json<'a> {
    out: &'a mut Vec<u8>,
    first: &'a mut Vec<bool>,
    memo: &'a mut Memo,
    ryu: ryu::Buffer,
}

impl<'a> Json<'a> {
    /// Starts writing into `buf` (cleared).
    pub fn new(buf: &'a mut Buffer) -> Json<'a> {
        buf.text.clear();
        buf.stack.clear();
        Json {
            out: &mut buf.text,
            first: &mut buf.stack,
            memo: &mut buf.memo,
            ryu: ryu::Buffer::new(),
        }
    }

    fn sep(&mut self) {
        if let Some(f) = self.first.last_mut() {
            if !*f {
                self.out.push(b',');
            }
            *f = false;
        }
    }

    fn key(&mut self, k: &str) {
        self.sep();
        self.out.push(b'"');
        self.out.extend_from_slice(k.as_bytes());
        self.out.extend_from_slice(b"\":");
    }

    /// `{`
    pub fn open(&mut self) -> &mut Self {
        self.sep();
        self.out.push(b'{');
        self.first.push(true);
        self
    }

    /// `"k":{`
    pub fn open_key(&mut self, k: &str) -> &mut Self {
        self.key(k);
        self.out.push(b'{');
        self.first.push(true);
        self
    }

    /// `}`
    pub fn close(&mut self) -> &mut Self {
        self.out.push(b'}');
        self.first.pop();
        self
    }

    /// `"k":[`
    pub fn open_array(&mut self, k: &str) -> &mut Self {
        self.key(k);
        self.out.push(b'[');
        self.first.push(true);
        self
    }

    /// `]`
    pub fn close_array(&mut self) -> &mut Self {
        self.out.push(b']');
        self.first.pop();
        self
    }

    /// `"k":[]`
    pub fn empty_array(&mut self, k: &str) -> &mut Self {
        self.key(k);
        self.out.extend_from_slice(b"[]");
        self
    }

    /// `"k":number` (null when not finite).
    pub fn num(&mut self, k: &str, v: f64) -> &mut Self {
        self.key(k);
        self.raw_num(v);
        self
    }

    fn raw_num(&mut self, v: f64) {
        if v.is_finite() {
            self.memo.push(&mut self.ryu, v, self.out);
        } else {
            self.out.extend_from_slice(b"null");
        }
    }

    /// An array element: number (null when not finite).
    pub fn item(&mut self, v: f64) -> &mut Self {
        self.sep();
        self.raw_num(v);
        self
    }

    /// `"k":integer`
    pub fn int(&mut self, k: &str, v: u64) -> &mut Self {
        self.key(k);
        self.out.extend_from_slice(itoa::Buffer::new().format(v).as_bytes());
        self
    }

    /// `"k":true|false`
    pub fn bool(&mut self, k: &str, v: bool) -> &mut Self {
        self.key(k);
        self.out.extend_from_slice(if v { b"true" } else { b"false" });
        self
    }

    /// `"k":"s"` (s must not need escaping beyond quotes and backslashes).
    pub fn str(&mut self, k: &str, s: &str) -> &mut Self {
        self.key(k);
        self.out.push(b'"');
        if s.bytes().all(|b| b >= 0x20 && b != b'"' && b != b'\\') {
            self.out.extend_from_slice(s.as_bytes());
            self.out.push(b'"');
            return self;
        }
        for c in s.chars() {
            match c {
                '"' => self.out.extend_from_slice(b"\\\""),
                '\\' => self.out.extend_from_slice(b"\\\\"),
                '\n' => self.out.extend_from_slice(b"\\n"),
                c if (c as u32) < 0x20 => {
                    use std::io::Write;
                    let _ = write!(self.out, "\\u{:04x}", c as u32);
                }
                c => self.out.extend_from_slice(c.encode_utf8(&mut [0; 4]).as_bytes()),
            }
        }
        self.out.push(b'"');
        self
    }

    /// `"k":{"sec":…,"nsec":…}` from nanoseconds.
    pub fn time(&mut self, k: &str, ns: u64) -> &mut Self {
        self.open_key(k)
            .int("sec", ns / 1_000_000_000)
            .int("nsec", ns % 1_000_000_000)
            .close()
    }

    /// `"k":{"x":…,"y":…,"z":…}`
    pub fn vec3(&mut self, k: &str, v: [f64; 3]) -> &mut Self {
        self.open_key(k).num("x", v[0]).num("y", v[1]).num("z", v[2]).close()
    }

    /// `"k":{"x":…,"y":…,"z":…,"w":…}`
    pub fn quat(&mut self, k: &str, q: [f64; 4]) -> &mut Self {
        self.open_key(k)
            .num("x", q[0])
            .num("y", q[1])
            .num("z", q[2])
            .num("w", q[3])
            .close()
    }

    /// `"k":{"r":…,"g":…,"b":…,"a":…}`
    pub fn color(&mut self, k: &str, c: [f64; 4]) -> &mut Self {
        self.open_key(k)
            .num("r", c[0])
            .num("g", c[1])
            .num("b", c[2])
            .num("a", c[3])
            .close()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The memo gives the text a fresh ryu gives, through hits, misses and slot collisions:
    /// serde_json (`float_roundtrip`) reads back every value bit for bit.
    #[test]
    fn memoized_numbers_read_back_exactly() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        // Few distinct values (many hits) mixed with fresh ones (misses that evict).
        let pool: Vec<f64> = (0..3 * MEMO_SIZE).map(|_| rng.random_range(-1e3..1e3)).collect();
        let mut buf = Buffer::default();
        for round in 0..20 {
            let values: Vec<f64> = (0..400)
                .map(|i| match i % 4 {
                    0 => pool[rng.random_range(0..pool.len())],
                    1 => f64::from_bits(rng.random::<u64>() & !(0x7ff << 52) | (0x3ff << 52)),
                    2 => [0.0, -0.0, 1.0, 5e-324, f64::MAX][i % 5],
                    _ => pool[round],
                })
                .collect();
            let mut j = Json::new(&mut buf);
            j.open().open_array("v");
            for v in &values {
                j.item(*v);
            }
            j.close_array().close();
            let back: serde_json::Value = serde_json::from_slice(&buf.text).unwrap();
            let back: Vec<f64> = back["v"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            assert_eq!(back.len(), values.len());
            for (a, b) in values.iter().zip(&back) {
                assert_eq!(a.to_bits(), b.to_bits(), "{a} came back as {b}");
            }
        }
    }
}
