//! How each kind of value in a block reads, writes back and is visited: numbers, vectors,
//! target names, enumerated words, files, grasps and the intent timeline.

use super::Cx;
use super::{Env, Field, Param, Slot, WriteBack, missing};
use crate::diag::{Diagnostic, ErrorKind};
use crate::files::ModelFile;
use crate::units::Dim;
use crate::values::{Name, NameParam, Num, Param as P, Vec3};
use std::path::Path;

/// A number (SI) or text: a quantity with a unit, or a distribution.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum Scalar {
    /// A bare number, in the field's SI unit.
    Number(f64),
    /// `40 N`, `150 ms`, `uniform(100 ms, 300 ms)`, `choice(10, 20)`.
    Text(String),
}

/// Three scalars (x, y, z) or (roll, pitch, yaw), as the file holds them.
pub type RawVec3 = [Scalar; 3];

/// A number as an instance writes it: plain when dimensionless, else `VALUE UNIT` in SI.
pub fn scalar(n: &Num) -> Scalar {
    let v = n.value();
    if n.dim == Dim::NONE {
        Scalar::Number(v)
    } else {
        Scalar::Text(format!("{v} {}", n.dim.si_unit()))
    }
}

/// A vector as an instance writes it.
pub fn vector(v: &Vec3) -> RawVec3 {
    [scalar(&v[0]), scalar(&v[1]), scalar(&v[2])]
}

fn describe_num(spec: &Field) -> String {
    if spec.integer {
        "whole number".into()
    } else if spec.dim == Dim::NONE {
        "number".into()
    } else {
        format!("{} ({})", spec.dim.quantity(), spec.dim.si_unit())
    }
}

impl Param for Num {
    type Raw = Scalar;

    fn read(cx: &mut Cx, path: &str, raw: Option<&Scalar>, spec: &Field, _env: &Env) -> Num {
        cx.num(path, raw, spec, spec.label)
    }

    fn write(&self, spec: &Field) -> Option<Scalar> {
        match (spec.write, spec.default) {
            (WriteBack::UnlessDefault, Some(d)) if self.param == P::Fixed(d) => None,
            _ => Some(scalar(self)),
        }
    }

    fn visit(&mut self, path: &str, f: &mut dyn FnMut(&str, Slot<'_>)) {
        f(path, Slot::Num(self));
    }

    fn kind(spec: &Field) -> String {
        describe_num(spec)
    }
}

/// A point or direction: three numbers, each with the field's spec; absent, each is the
/// field's default (0 when it has none).
impl Param for Vec3 {
    type Raw = RawVec3;

    fn read(cx: &mut Cx, path: &str, raw: Option<&RawVec3>, spec: &Field, _env: &Env) -> Vec3 {
        cx.vec3(path, raw, spec, spec.label, [spec.default.unwrap_or(0.0); 3])
    }

    fn write(&self, _spec: &Field) -> Option<RawVec3> {
        Some(vector(self))
    }

    fn visit(&mut self, path: &str, f: &mut dyn FnMut(&str, Slot<'_>)) {
        for (i, x) in self.iter_mut().enumerate() {
            f(&format!("{path}[{i}]"), Slot::Num(x));
        }
    }

    fn kind(spec: &Field) -> String {
        format!("[x, y, z], {}", describe_num(spec))
    }
}

/// A vector that may be absent (`None`), written back only when given.
impl Param for Option<Vec3> {
    type Raw = RawVec3;

    fn read(cx: &mut Cx, path: &str, raw: Option<&RawVec3>, spec: &Field, env: &Env) -> Option<Vec3> {
        raw.map(|r| Vec3::read(cx, path, Some(r), spec, env))
    }

    fn write(&self, spec: &Field) -> Option<RawVec3> {
        self.as_ref().and_then(|v| v.write(spec))
    }

    fn visit(&mut self, path: &str, f: &mut dyn FnMut(&str, Slot<'_>)) {
        if let Some(v) = self {
            v.visit(path, f);
        }
    }

    fn kind(spec: &Field) -> String {
        format!("[x, y, z], {}, optional", describe_num(spec))
    }
}

/// A target of `environment.targets`, by name or as `choice(A, B)`; always required.
impl Param for Name {
    type Raw = String;

    fn read(cx: &mut Cx, path: &str, raw: Option<&String>, spec: &Field, env: &Env) -> Name {
        match raw {
            Some(text) => cx.name(path, text, env.targets, spec.label),
            None => {
                missing(cx, path, spec, "a target name from environment.targets");
                Name {
                    param: NameParam::Fixed(String::new()),
                    span: cx.span(path),
                }
            }
        }
    }

    fn write(&self, _spec: &Field) -> Option<String> {
        Some(self.value().to_string())
    }

    fn visit(&mut self, path: &str, f: &mut dyn FnMut(&str, Slot<'_>)) {
        f(path, Slot::Name(self));
    }

    fn kind(_spec: &Field) -> String {
        "target name".into()
    }
}

/// A target that may be absent (`None`: the field's stated fallback), written back only when
/// given.
impl Param for Option<Name> {
    type Raw = String;

    fn read(cx: &mut Cx, path: &str, raw: Option<&String>, spec: &Field, env: &Env) -> Option<Name> {
        raw.map(|r| Name::read(cx, path, Some(r), spec, env))
    }

    fn write(&self, spec: &Field) -> Option<String> {
        self.as_ref().and_then(|v| v.write(spec))
    }

    fn visit(&mut self, path: &str, f: &mut dyn FnMut(&str, Slot<'_>)) {
        if let Some(v) = self {
            v.visit(path, f);
        }
    }

    fn kind(_spec: &Field) -> String {
        "target name, optional".into()
    }
}

/// A value from a fixed set of words.
pub trait Word: Copy + PartialEq + Sized + 'static {
    /// The words and their values, the default first when there is one.
    const WORDS: &'static [(&'static str, Self)];
    /// What messages call the set (`SNG space`).
    const WHAT: &'static str;
    /// The value when the key is absent (`None`: the key is required).
    const DEFAULT: Option<Self>;
    /// A hint for an unknown word that resembles none of them.
    const HELP: Option<&'static str> = None;
    /// What each word means, for messages.
    fn expected() -> String {
        let w: Vec<&str> = Self::WORDS.iter().map(|(w, _)| *w).collect();
        w.join(" or ")
    }
    /// The word of a value.
    fn word(self) -> &'static str {
        Self::WORDS.iter().find(|(_, v)| *v == self).map_or("", |(w, _)| w)
    }
}

/// Implements [`Param`] for a [`Word`] type.
#[macro_export]
macro_rules! word_param {
    ($t:ty) => {
        impl $crate::params::Param for $t {
            type Raw = String;

            fn read(
                cx: &mut $crate::params::Cx,
                path: &str,
                raw: Option<&String>,
                spec: &$crate::params::Field,
                env: &$crate::params::Env,
            ) -> Self {
                $crate::params::kinds::read_word(cx, path, raw, spec, env)
            }

            fn write(&self, spec: &$crate::params::Field) -> Option<String> {
                $crate::params::kinds::write_word(*self, spec)
            }

            fn kind(_spec: &$crate::params::Field) -> String {
                <$t as $crate::params::kinds::Word>::expected()
            }
        }
    };
}

/// Reads a word (for [`word_param!`]).
pub fn read_word<W: Word>(cx: &mut Cx, path: &str, raw: Option<&String>, spec: &Field, _env: &Env) -> W {
    let first = W::WORDS[0].1;
    let Some(text) = raw else {
        return match W::DEFAULT {
            Some(d) => d,
            None => {
                missing(cx, path, spec, &W::expected());
                first
            }
        };
    };
    if let Some((_, v)) = W::WORDS.iter().find(|(w, _)| w == text) {
        return *v;
    }
    let words: Vec<&str> = W::WORDS.iter().map(|(w, _)| *w).collect();
    let d = Diagnostic::new(
        ErrorKind::UnknownVariant,
        cx.span(path),
        format!("unknown {} `{text}`", W::WHAT),
    )
    .expected(W::expected())
    .suggest(text, words.iter().copied());
    cx.push(match (d.help.is_none(), W::HELP) {
        (true, Some(h)) => d.help(h),
        _ => d,
    });
    first
}

/// Writes a word (for [`word_param!`]): left out when it is the default and the field says so.
pub fn write_word<W: Word>(w: W, spec: &Field) -> Option<String> {
    match (spec.write, W::DEFAULT) {
        (WriteBack::UnlessDefault, Some(d)) if d == w => None,
        _ => Some(w.word().to_string()),
    }
}

/// A file the scenario names, read when it is loaded: `PATH`, or `{ file: PATH, sha256: HEX }`
/// pinned to its hash (as an instance writes it).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum RawFile {
    /// A path, relative to the scenario file (or absolute).
    Path(String),
    /// A path and the SHA-256 its bytes must have (lowercase hex).
    Pinned {
        /// The path.
        file: String,
        /// SHA-256 of its bytes.
        sha256: String,
    },
}

/// The conflict resolver's classifier model file, when one is named.
impl Param for Option<ModelFile> {
    type Raw = RawFile;

    fn read(cx: &mut Cx, path: &str, raw: Option<&RawFile>, spec: &Field, env: &Env) -> Option<ModelFile> {
        let train = trainer(spec);
        let Some(raw) = raw else {
            if spec.required {
                crate::params::missing(cx, path, spec, &format!("a model file path (`{train}` writes one)"));
            }
            return None;
        };
        match raw {
            RawFile::Path(p) => model_file(cx, path, p, None, env.files, train),
            RawFile::Pinned { file, sha256 } => model_file(cx, path, file, Some(sha256), env.files, train),
        }
    }

    fn write(&self, _spec: &Field) -> Option<RawFile> {
        self.as_ref().map(|m| RawFile::Pinned {
            file: m.path.clone(),
            sha256: m.sha256.clone(),
        })
    }

    fn kind(_spec: &Field) -> String {
        "file path, optional".into()
    }
}

/// The command that trains the model a field names.
fn trainer(spec: &Field) -> &'static str {
    if spec.label.contains("TP-GMM") {
        "dyad train tp-gmm"
    } else if spec.label.contains("intent") {
        "dyad train intent-dqn"
    } else if spec.label.contains("primitives") {
        "dyad train promp"
    } else {
        "dyad train conflict-classifier"
    }
}

/// Reads the model a controller names (`controller.model`, at `at`: a resolver's classifier
/// or a TP-GMM), checks it against `sha256` when given; `None` after reporting a problem. Its
/// contents are the engine's to check.
fn model_file(
    cx: &mut Cx,
    at: &str,
    written: &str,
    sha256: Option<&str>,
    files: &crate::files::Files,
    train: &str,
) -> Option<ModelFile> {
    let span = cx.span(at);
    let p = Path::new(written);
    let path = match files.dir {
        Some(dir) if p.is_relative() => {
            let joined = dir.join(p);
            std::path::absolute(&joined).unwrap_or(joined)
        }
        _ => p.to_path_buf(),
    };
    let shown = path.display().to_string();
    // A trace carries intent networks in their own slot, every other model in the one a
    // controller's model (or a teleoperation task's primitives) uses.
    let carried = if train == "dyad train intent-dqn" {
        files.intent
    } else {
        files.classifier
    };
    let bytes: Vec<u8> = match carried {
        Some(b) => b.to_vec(),
        None => match crate::files::read_bounded(&path, crate::files::MAX_MODEL_BYTES, "a model file") {
            Ok(b) => b,
            Err(
                e @ crate::files::ReadError {
                    why: crate::files::Why::TooLarge { .. },
                    ..
                },
            ) => {
                cx.push(
                    Diagnostic::new(ErrorKind::Limit, span, e.to_string())
                        .help(format!("train a smaller model with `{train}`")),
                );
                return None;
            }
            Err(e) => {
                cx.push(Diagnostic::new(ErrorKind::Io, span, e.to_string()).help(format!(
                    "the path is relative to the scenario file's folder; train one with `{train} --out {shown}`"
                )));
                return None;
            }
        },
    };
    let sha = crate::files::sha256_hex(&bytes);
    if let Some(want) = sha256
        && !want.eq_ignore_ascii_case(&sha)
    {
        cx.push(
            Diagnostic::new(
                ErrorKind::BadModel,
                cx.span(&format!("{at}.sha256")),
                format!("{shown} has SHA-256 {sha}, not the {want} this scenario was written with"),
            )
            .help("the model changed since the instance was saved: restore it, or write the path alone to accept the new file"),
        );
        return None;
    }
    Some(ModelFile {
        path: shown,
        bytes: bytes.into(),
        sha256: sha,
    })
}
