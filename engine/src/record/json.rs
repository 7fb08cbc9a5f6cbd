//! Message payloads as JSON text, written into a reused buffer (no allocation per message).
//!
//! Floats are written in ryu's shortest round-trip form (formatted by zmij, which gives the
//! same digits in about half the time; see [`Slot::push`]), so a reader with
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
    /// The last time written and its text (`{"sec":…,"nsec":…}`): every message of a tick
    /// carries the same stamp.
    stamp: (u64, Vec<u8>),
    cells: Cells,
}

/// The tick's row as number text, each column formatted once: `/signals` copies it whole
/// and the typed topics copy the columns they show.
#[derive(Default)]
struct Cells {
    /// The columns' texts, comma-separated.
    text: Vec<u8>,
    /// Where column i's text lies in `text`.
    spans: Vec<(u32, u32)>,
    /// Column i's last value and its text: most columns keep their value from tick to
    /// tick (targets, flags, a resting body), and a column's own slot finds that without
    /// hashing.
    last: Vec<Slot>,
}

impl Buffer {
    /// Formats the tick's row (non-finite values as `null`) for [`Json::row`] and
    /// [`Json::cell`].
    pub fn set_row(&mut self, row: &[f64]) {
        let c = &mut self.cells;
        c.text.clear();
        c.spans.clear();
        c.last.resize(row.len(), Slot::EMPTY);
        let mut fmt = zmij::Buffer::new();
        for (i, (v, slot)) in row.iter().zip(&mut c.last).enumerate() {
            if i > 0 {
                c.text.push(b',');
            }
            let start = c.text.len() as u32;
            if v.is_finite() {
                slot.push(&mut fmt, *v, &mut c.text);
            } else {
                c.text.extend_from_slice(b"null");
            }
            c.spans.push((start, c.text.len() as u32));
        }
    }
}

/// Entries of the number memo (a power of two).
const MEMO_SIZE: usize = 512;

/// A direct-mapped memo of number text by the f64's bits, for the numbers that are not a
/// column of the row (an orientation from roll–pitch–yaw, a joint's acceleration, the
/// scene's arrows): many keep their value from tick to tick. A hit copies the stored text, a
/// miss formats and overwrites the slot: the output is the same text either way, so the
/// memo cannot change a file's bytes.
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
            slots: vec![Slot::EMPTY; MEMO_SIZE],
        }
    }
}

impl Memo {
    /// Appends the shortest round-trip text of finite `v` to `out`.
    fn push(&mut self, fmt: &mut zmij::Buffer, v: f64, out: &mut Vec<u8>) {
        let bits = v.to_bits();
        let i = (bits.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> (64 - MEMO_SIZE.trailing_zeros())) as usize;
        self.slots[i].push(fmt, v, out);
    }
}

impl Slot {
    /// An empty slot: it holds the bits of a NaN, and only finite numbers are stored, so no
    /// value ever matches it.
    const EMPTY: Slot = Slot {
        bits: u64::MAX,
        len: 0,
        text: [0; 24],
    };

    /// Appends the text of finite `v` to `out`, formatting it only when the slot holds
    /// another value.
    ///
    /// zmij writes the digits ryu writes but marks a positive exponent with `+`
    /// (`1e+16`, ryu `1e16`); the `+` is dropped so that traces keep ryu's text, the text
    /// every earlier recording has (checked against ryu in the tests below).
    #[inline(always)]
    fn push(&mut self, fmt: &mut zmij::Buffer, v: f64, out: &mut Vec<u8>) {
        let bits = v.to_bits();
        if self.bits != bits {
            let s = fmt.format_finite(v).as_bytes();
            // The longest text is 24 bytes ("-2.2250738585072014e-308"), 25 with a `+`.
            let len = match s.iter().position(|&b| b == b'+') {
                Some(p) => {
                    self.text[..p].copy_from_slice(&s[..p]);
                    self.text[p..s.len() - 1].copy_from_slice(&s[p + 1..]);
                    s.len() - 1
                }
                None => {
                    self.text[..s.len()].copy_from_slice(s);
                    s.len()
                }
            };
            self.len = len as u8;
            self.bits = bits;
        }
        // A fixed-size copy (inlined moves, no `memcpy` call) and a cut to the text's length.
        let end = out.len() + self.len as usize;
        out.extend_from_slice(&self.text);
        out.truncate(end);
    }
}

/// A JSON writer over a [`Buffer`].
pub struct Json<'a> {
    out: &'a mut Vec<u8>,
    first: &'a mut Vec<bool>,
    memo: &'a mut Memo,
    stamp: &'a mut (u64, Vec<u8>),
    cells: &'a Cells,
    fmt: zmij::Buffer,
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
            stamp: &mut buf.stamp,
            cells: &buf.cells,
            fmt: zmij::Buffer::new(),
        }
    }

    #[inline(always)]
    fn sep(&mut self) {
        if let Some(f) = self.first.last_mut() {
            if !*f {
                self.out.push(b',');
            }
            *f = false;
        }
    }

    #[inline(always)]
    fn key(&mut self, k: &str) {
        self.sep();
        self.out.push(b'"');
        self.out.extend_from_slice(k.as_bytes());
        self.out.extend_from_slice(b"\":");
    }

    /// `{`
    #[inline(always)]
    pub fn open(&mut self) -> &mut Self {
        self.sep();
        self.out.push(b'{');
        self.first.push(true);
        self
    }

    /// `"k":{`
    #[inline(always)]
    pub fn open_key(&mut self, k: &str) -> &mut Self {
        self.key(k);
        self.out.push(b'{');
        self.first.push(true);
        self
    }

    /// `}`
    #[inline(always)]
    pub fn close(&mut self) -> &mut Self {
        self.out.push(b'}');
        self.first.pop();
        self
    }

    /// `"k":[`
    #[inline(always)]
    pub fn open_array(&mut self, k: &str) -> &mut Self {
        self.key(k);
        self.out.push(b'[');
        self.first.push(true);
        self
    }

    /// `]`
    #[inline(always)]
    pub fn close_array(&mut self) -> &mut Self {
        self.out.push(b']');
        self.first.pop();
        self
    }

    /// `"k":[]`
    #[inline(always)]
    pub fn empty_array(&mut self, k: &str) -> &mut Self {
        self.key(k);
        self.out.extend_from_slice(b"[]");
        self
    }

    /// `"k":number` (null when not finite).
    #[inline(always)]
    pub fn num(&mut self, k: &str, v: f64) -> &mut Self {
        self.key(k);
        self.raw_num(v);
        self
    }

    #[inline(always)]
    fn raw_num(&mut self, v: f64) {
        if v.is_finite() {
            self.memo.push(&mut self.fmt, v, self.out);
        } else {
            self.out.extend_from_slice(b"null");
        }
    }

    /// `"k":[…]`: the row of [`Buffer::set_row`], every column in order.
    pub fn row(&mut self, k: &str) -> &mut Self {
        self.key(k);
        self.out.push(b'[');
        self.out.extend_from_slice(&self.cells.text);
        self.out.push(b']');
        self
    }

    /// `"k":number`: column `i` of the row of [`Buffer::set_row`].
    #[inline(always)]
    pub fn cell(&mut self, k: &str, i: usize) -> &mut Self {
        self.key(k);
        let (a, b) = self.cells.spans[i];
        self.out.extend_from_slice(&self.cells.text[a as usize..b as usize]);
        self
    }

    /// `"k":{"x":…,"y":…,"z":…}` from columns `i`, `i + 1`, `i + 2` of the row.
    pub fn cell_vec3(&mut self, k: &str, i: usize) -> &mut Self {
        self.open_key(k).cell("x", i).cell("y", i + 1).cell("z", i + 2).close()
    }

    /// `"k":integer`
    #[inline(always)]
    pub fn int(&mut self, k: &str, v: u64) -> &mut Self {
        self.key(k);
        self.out.extend_from_slice(itoa::Buffer::new().format(v).as_bytes());
        self
    }

    /// `"k":true|false`
    #[inline(always)]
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
        self.key(k);
        self.stamp_text(ns);
        self
    }

    /// A whole object, `{"timestamp":{…}` followed by `rest`: the rest of an object written
    /// once for all ticks (a static scene entity), from just after its stamp to its `}`.
    pub fn stamped(&mut self, ns: u64, rest: &[u8]) -> &mut Self {
        self.sep();
        self.out.extend_from_slice(b"{\"timestamp\":");
        self.stamp_text(ns);
        self.out.extend_from_slice(rest);
        self
    }

    fn stamp_text(&mut self, ns: u64) {
        let (at, text) = &mut *self.stamp;
        if *at != ns || text.is_empty() {
            *at = ns;
            text.clear();
            text.extend_from_slice(b"{\"sec\":");
            text.extend_from_slice(itoa::Buffer::new().format(ns / 1_000_000_000).as_bytes());
            text.extend_from_slice(b",\"nsec\":");
            text.extend_from_slice(itoa::Buffer::new().format(ns % 1_000_000_000).as_bytes());
            text.push(b'}');
        }
        self.out.extend_from_slice(text);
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

    /// The text of every number is ryu's (what traces have always held): for random bit
    /// patterns (every exponent), values in the ranges a run records, and the extremes,
    /// through the memo's misses and hits.
    #[test]
    fn number_text_is_ryus() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut values: Vec<f64> = (0..200_000)
            .map(|i| match i % 3 {
                0 => f64::from_bits(rng.random::<u64>()),
                1 => rng.random_range(-5.0..5.0),
                _ => rng.random_range(-1e-4..1e-4),
            })
            .filter(|v| v.is_finite())
            .collect();
        values.extend([0.0, -0.0, 1.0, 1e15, 1e16, -1e16, 1e-7, 5e-324, f64::MAX, f64::MIN, 0.1]);
        let mut buf = Buffer::default();
        let mut reference = ryu::Buffer::new();
        for pass in 0..2 {
            buf.set_row(&values);
            for (i, v) in values.iter().enumerate() {
                let (a, b) = buf.cells.spans[i];
                let text = std::str::from_utf8(&buf.cells.text[a as usize..b as usize]).unwrap();
                assert_eq!(text, reference.format_finite(*v), "pass {pass}, {v:e}");
            }
        }
    }

    /// The row's column slots and the hashed memo give text that serde_json
    /// (`float_roundtrip`) reads back bit for bit, through hits, misses and slot collisions.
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
            buf.set_row(&values);
            let mut j = Json::new(&mut buf);
            j.open().row("v").close();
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
            // The same values through the hashed memo (`num`, for numbers that are not
            // columns), whose 3 × 512 pooled values collide and evict.
            let keys: Vec<String> = (0..values.len()).map(|i| format!("k{i}")).collect();
            let mut j = Json::new(&mut buf);
            j.open();
            for (k, v) in keys.iter().zip(&values) {
                j.num(k, *v);
            }
            j.close();
            let back: serde_json::Value = serde_json::from_slice(&buf.text).unwrap();
            for (k, a) in keys.iter().zip(&values) {
                assert_eq!(back[k].as_f64().unwrap().to_bits(), a.to_bits(), "{k}: {a}");
            }
            // A column copied on its own (what the typed topics do) reads back the same.
            for (i, a) in values.iter().enumerate().step_by(37) {
                let mut j = Json::new(&mut buf);
                j.open().cell("x", i).close();
                let one: serde_json::Value = serde_json::from_slice(&buf.text).unwrap();
                assert_eq!(one["x"].as_f64().unwrap().to_bits(), a.to_bits());
            }
        }
    }
}
