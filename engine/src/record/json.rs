//! Message payloads as JSON text, written into a reused buffer (no allocation per message).
//!
//! Floats are written with ryu's shortest round-trip form, so a reader with
//! `float_roundtrip` (serde_json) or Python's `json` gets the exact f64 back; non-finite
//! values are written as `null`. Times are `{"sec", "nsec"}` objects from the integer
//! nanosecond clock.

/// A JSON writer's reusable storage: the text and the nesting stack.
#[derive(Default)]
pub struct Buffer {
    /// The text of the last message.
    pub text: String,
    stack: Vec<bool>,
}

/// A JSON writer over a [`Buffer`].
pub struct Json<'a> {
    out: &'a mut String,
    first: &'a mut Vec<bool>,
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
            ryu: ryu::Buffer::new(),
        }
    }

    fn sep(&mut self) {
        if let Some(f) = self.first.last_mut() {
            if !*f {
                self.out.push(',');
            }
            *f = false;
        }
    }

    fn key(&mut self, k: &str) {
        self.sep();
        self.out.push('"');
        self.out.push_str(k);
        self.out.push_str("\":");
    }

    /// `{`
    pub fn open(&mut self) -> &mut Self {
        self.sep();
        self.out.push('{');
        self.first.push(true);
        self
    }

    /// `"k":{`
    pub fn open_key(&mut self, k: &str) -> &mut Self {
        self.key(k);
        self.out.push('{');
        self.first.push(true);
        self
    }

    /// `}`
    pub fn close(&mut self) -> &mut Self {
        self.out.push('}');
        self.first.pop();
        self
    }

    /// `"k":[`
    pub fn open_array(&mut self, k: &str) -> &mut Self {
        self.key(k);
        self.out.push('[');
        self.first.push(true);
        self
    }

    /// `]`
    pub fn close_array(&mut self) -> &mut Self {
        self.out.push(']');
        self.first.pop();
        self
    }

    /// `"k":[]`
    pub fn empty_array(&mut self, k: &str) -> &mut Self {
        self.key(k);
        self.out.push_str("[]");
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
            let s = self.ryu.format_finite(v);
            self.out.push_str(s);
        } else {
            self.out.push_str("null");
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
        use std::fmt::Write;
        let _ = write!(self.out, "{v}");
        self
    }

    /// `"k":true|false`
    pub fn bool(&mut self, k: &str, v: bool) -> &mut Self {
        self.key(k);
        self.out.push_str(if v { "true" } else { "false" });
        self
    }

    /// `"k":"s"` (s must not need escaping beyond quotes and backslashes).
    pub fn str(&mut self, k: &str, s: &str) -> &mut Self {
        self.key(k);
        self.out.push('"');
        for c in s.chars() {
            match c {
                '"' => self.out.push_str("\\\""),
                '\\' => self.out.push_str("\\\\"),
                '\n' => self.out.push_str("\\n"),
                c if (c as u32) < 0x20 => {
                    use std::fmt::Write;
                    let _ = write!(self.out, "\\u{:04x}", c as u32);
                }
                c => self.out.push(c),
            }
        }
        self.out.push('"');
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
