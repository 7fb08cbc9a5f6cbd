//! The random-forest interaction classifier (S3 §3.1.3): 100 trees of unlimited depth over
//! the 30 haptic features, labels WH = 1, CD = 2, CP = 3.
//!
//! Trees are grown by smartcore's `RandomForestClassifier` (bootstrap samples, √30 = 5
//! candidate features per split, Gini; scikit-learn's defaults, which S3 used). To use both
//! cores, the forest is grown as [`CHUNKS`] smartcore forests of `n_trees / CHUNKS` trees with
//! seeds derived from the training seed, fitted in parallel; the chunk count is fixed, so
//! the model does not depend on the number of threads.
//!
//! The grown trees are copied into a flat form ([`Forest`]) for three reasons smartcore's
//! own type cannot meet: one vote over all 100 trees (smartcore votes within one forest),
//! a compact versioned file (smartcore's serde form of a 100-tree forest on this data is
//! tens of megabytes of JSON) and a prediction without allocation inside the control loop.
//! The copy reads smartcore's serde form of its trees (`nodes[i].split_feature`,
//! `split_value`, `true_child`, `false_child`, `output`), which is why the version is pinned
//! (`=0.7.0`); a test checks that the flat forest predicts exactly what smartcore predicts.
//! Decision rule as smartcore's: `x[feature] <= threshold` goes to the true child; the
//! forest's label is the most voted, ties to the lowest label.
//!
//! File format (version [`FORMAT`]): the 8 bytes `DYADRF\0\n`, a little-endian u32 format
//! version, a u32 length and that many bytes of JSON metadata ([`ModelInfo`]), the u64
//! length of the uncompressed trees, then one zstd frame (with its content checksum)
//! holding, per tree in depth-first preorder, a u32 node count and per node (16 bytes) the
//! feature (u16, `u16::MAX` for a leaf), the leaf's class index (u16), the index of the
//! false child (u32; the true child is the next node) and the threshold (f64 bits), all
//! little-endian. Floats are stored as bits, so a loaded forest is bit-identical to the
//! trained one.

use super::features::N_FEATURES;
use serde::{Deserialize, Serialize};
use smartcore::ensemble::random_forest_classifier::{RandomForestClassifier, RandomForestClassifierParameters};
use smartcore::linalg::basic::matrix::DenseMatrix;

/// The file's first bytes.
pub const MAGIC: &[u8; 8] = b"DYADRF\0\n";
/// The file format version this build reads and writes.
pub const FORMAT: u32 = 1;
/// smartcore forests grown in parallel and joined (fixed, so the model is independent of the
/// thread count).
pub const CHUNKS: usize = 4;
/// The feature set the model was trained on (docs/algorithms.md §5, this build's reconstruction).
pub const FEATURE_SET: &str = "s3-haptic-30/v1";

const LEAF: u16 = u16::MAX;

/// One node, 16 bytes. Trees are stored in preorder, so a split's true child is the next
/// node; `no` is the index of its false child.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Node {
    feature: u16,
    class: u16,
    no: u32,
    threshold: f64,
}

/// A node as smartcore's serde form gives it, before the preorder copy.
#[derive(Clone, Copy, Debug)]
struct Grown {
    feature: u16,
    class: u16,
    threshold: f64,
    yes: u32,
    no: u32,
}

/// What a model file says about itself.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelInfo {
    /// Feature set ([`FEATURE_SET`]).
    pub features: String,
    /// Label values by class index (WH 1, CD 2, CP 3).
    pub labels: Vec<u32>,
    /// Number of trees.
    pub trees: usize,
    /// Training seed.
    pub seed: u64,
    /// The dyad version that trained it.
    pub trained_by: String,
    /// Free-form provenance: the command, the data's hash, the held-out scores.
    pub provenance: serde_json::Value,
}

/// A trained forest.
#[derive(Clone, Debug, PartialEq)]
pub struct Forest {
    info: ModelInfo,
    trees: Vec<Vec<Node>>,
}

/// Why a model could not be trained, read or used.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// Training input that cannot be fitted (what is wrong with it).
    Training(String),
    /// smartcore failed, or the layout of its trees is not the one this build reads.
    Smartcore(String),
    /// Bytes that are not a valid `.rf` model (what is wrong with them).
    File(String),
    /// A model file that cannot be used, and which.
    Unusable {
        /// The file, as the scenario names it (or the shipped model's path).
        file: String,
        /// Why.
        why: Box<ModelError>,
    },
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModelError::Training(s) | ModelError::Smartcore(s) | ModelError::File(s) => f.write_str(s),
            ModelError::Unusable { file, why } => write!(f, "the classifier model {file}: {why}"),
        }
    }
}

impl std::error::Error for ModelError {}

fn smartcore(s: impl Into<String>) -> ModelError {
    ModelError::Smartcore(s.into())
}

fn file(s: impl Into<String>) -> ModelError {
    ModelError::File(s.into())
}

fn training(s: impl Into<String>) -> ModelError {
    ModelError::Training(s.into())
}

/// The smartcore model type one chunk is grown as.
type Smart = RandomForestClassifier<f64, u32, DenseMatrix<f64>, Vec<u32>>;

/// The parameters of chunk `j` of a forest of `n_trees` trees (S3: 100, unlimited depth).
fn chunk_params(n_trees: usize, seed: u64, j: usize) -> RandomForestClassifierParameters {
    let per = n_trees.div_ceil(CHUNKS);
    let here = per.min(n_trees.saturating_sub(per * j));
    RandomForestClassifierParameters::default()
        .with_n_trees(here as u16)
        .with_seed(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(1000 * j as u64))
}

/// Grows one smartcore chunk.
fn grow_chunk(
    x: &DenseMatrix<f64>,
    y: &Vec<u32>,
    params: RandomForestClassifierParameters,
) -> Result<Smart, ModelError> {
    RandomForestClassifier::fit(x, y, params).map_err(|e| smartcore(format!("smartcore could not fit the forest: {e}")))
}

/// Copies smartcore's trees into the flat form through their serde representation.
fn flatten(model: &Smart, labels: &[u32]) -> Result<Vec<Vec<Node>>, ModelError> {
    let v = serde_json::to_value(model).map_err(|e| smartcore(format!("cannot read smartcore's trees: {e}")))?;
    let bad = |what: &str| smartcore(format!("smartcore's tree layout changed ({what}); update forest.rs"));
    let classes: Vec<u32> = v["classes"]
        .as_array()
        .ok_or_else(|| bad("classes"))?
        .iter()
        .map(|c| c.as_u64().map(|c| c as u32))
        .collect::<Option<_>>()
        .ok_or_else(|| bad("class values"))?;
    let mut out = Vec::new();
    for t in v["trees"].as_array().ok_or_else(|| bad("trees"))? {
        let tree_classes: Vec<u32> = t["classes"]
            .as_array()
            .ok_or_else(|| bad("tree classes"))?
            .iter()
            .filter_map(|c| c.as_u64().map(|c| c as u32))
            .collect();
        if tree_classes != classes {
            return Err(bad("a tree has other classes than its forest"));
        }
        let mut nodes = Vec::new();
        for n in t["nodes"].as_array().ok_or_else(|| bad("nodes"))? {
            let class_of = |i: u64| -> Result<u16, ModelError> {
                let label = classes.get(i as usize).ok_or_else(|| bad("leaf output"))?;
                labels
                    .iter()
                    .position(|l| l == label)
                    .map(|p| p as u16)
                    .ok_or_else(|| bad("label"))
            };
            let class = class_of(n["output"].as_u64().ok_or_else(|| bad("output"))?)?;
            let node = match (n["true_child"].as_u64(), n["false_child"].as_u64()) {
                (Some(yes), Some(no)) => Grown {
                    feature: n["split_feature"].as_u64().ok_or_else(|| bad("split_feature"))? as u16,
                    class,
                    // smartcore treats a missing split value as NaN: every comparison false.
                    threshold: n["split_value"].as_f64().unwrap_or(f64::NAN),
                    yes: yes as u32,
                    no: no as u32,
                },
                _ => Grown {
                    feature: LEAF,
                    class,
                    threshold: 0.0,
                    yes: 0,
                    no: 0,
                },
            };
            nodes.push(node);
        }
        out.push(preorder(&nodes).ok_or_else(|| bad("a child index out of range or a cycle"))?);
    }
    Ok(out)
}

/// The tree in depth-first preorder (a node's true child right after it): smartcore grows
/// trees breadth-first, which scatters a root-to-leaf walk over the whole tree; preorder
/// keeps half of each walk's steps on the next node in memory (measured: `cargo bench
/// -p dyad-engine --bench tick -- resolver/sample`, README).
fn preorder(nodes: &[Grown]) -> Option<Vec<Node>> {
    let mut order = Vec::with_capacity(nodes.len());
    let mut stack = vec![0usize];
    while let Some(i) = stack.pop() {
        let n = nodes.get(i)?;
        order.push(i);
        if order.len() > nodes.len() {
            return None;
        }
        if n.feature != LEAF {
            stack.push(n.no as usize);
            stack.push(n.yes as usize);
        }
    }
    let mut at = vec![u32::MAX; nodes.len()];
    for (new, &old) in order.iter().enumerate() {
        at[old] = new as u32;
    }
    order
        .iter()
        .enumerate()
        .map(|(new, &old)| {
            let g = nodes[old];
            let mut n = Node {
                feature: g.feature,
                class: g.class,
                no: 0,
                threshold: g.threshold,
            };
            if g.feature != LEAF {
                // Preorder puts the true child right after its parent.
                if *at.get(g.yes as usize)? as usize != new + 1 {
                    return None;
                }
                n.no = *at.get(g.no as usize)?;
            }
            Some(n)
        })
        .collect()
}

fn matrix(x: &[[f64; N_FEATURES]]) -> Result<DenseMatrix<f64>, ModelError> {
    let flat: Vec<f64> = x.iter().flat_map(|r| r.iter().copied()).collect();
    DenseMatrix::new(x.len(), N_FEATURES, flat, false).map_err(|e| training(format!("bad training matrix: {e}")))
}

impl Forest {
    /// Trains a forest of `n_trees` trees on rows `x` with labels `y` (values from
    /// `labels`), with `threads` worker threads (the result does not depend on it).
    pub fn fit(
        x: &[[f64; N_FEATURES]],
        y: &[u32],
        labels: &[u32],
        n_trees: usize,
        seed: u64,
        threads: usize,
    ) -> Result<Forest, ModelError> {
        if x.len() != y.len() || x.is_empty() {
            return Err(training(format!("{} feature rows for {} labels", x.len(), y.len())));
        }
        if let Some(l) = y.iter().find(|l| !labels.contains(l)) {
            return Err(training(format!("label {l} is not one of {labels:?}")));
        }
        if n_trees == 0 || n_trees > u16::MAX as usize * CHUNKS {
            return Err(training(format!("cannot grow {n_trees} trees")));
        }
        let m = matrix(x)?;
        let yv: Vec<u32> = y.to_vec();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.max(1))
            .build()
            .map_err(|e| training(format!("cannot start the training threads: {e}")))?;
        let chunks: Vec<usize> = (0..CHUNKS)
            .filter(|&j| chunk_params(n_trees, seed, j).n_trees > 0)
            .collect();
        let grown: Vec<Result<Vec<Vec<Node>>, ModelError>> = pool.install(|| {
            use rayon::prelude::*;
            chunks
                .par_iter()
                .map(|&j| flatten(&grow_chunk(&m, &yv, chunk_params(n_trees, seed, j))?, labels))
                .collect()
        });
        let mut trees = Vec::with_capacity(n_trees);
        for g in grown {
            trees.extend(g?);
        }
        Ok(Forest {
            info: ModelInfo {
                features: FEATURE_SET.into(),
                labels: labels.to_vec(),
                trees: trees.len(),
                seed,
                trained_by: env!("CARGO_PKG_VERSION").into(),
                provenance: serde_json::Value::Null,
            },
            trees,
        })
    }

    /// The model's self-description.
    pub fn info(&self) -> &ModelInfo {
        &self.info
    }

    /// Replaces the provenance record (the trainer's report).
    pub fn set_provenance(&mut self, p: serde_json::Value) {
        self.info.provenance = p;
    }

    /// Total nodes over all trees.
    pub fn nodes(&self) -> usize {
        self.trees.iter().map(Vec::len).sum()
    }

    /// The predicted label of one feature row (majority of the trees, ties to the lowest).
    pub fn predict(&self, x: &[f64; N_FEATURES]) -> u32 {
        let mut votes = [0u32; 8];
        for t in &self.trees {
            let mut i = 0usize;
            loop {
                let n = &t[i];
                if n.feature == LEAF {
                    votes[n.class as usize & 7] += 1;
                    break;
                }
                i = if x[n.feature as usize] <= n.threshold {
                    i + 1
                } else {
                    n.no as usize
                };
            }
        }
        let k = self.info.labels.len().min(8);
        let mut best = 0;
        for c in 1..k {
            if votes[c] > votes[best] {
                best = c;
            }
        }
        self.info.labels[best]
    }

    /// The file bytes (format [`FORMAT`]).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut body = Vec::new();
        for t in &self.trees {
            body.extend_from_slice(&(t.len() as u32).to_le_bytes());
            for n in t {
                body.extend_from_slice(&n.feature.to_le_bytes());
                body.extend_from_slice(&n.class.to_le_bytes());
                body.extend_from_slice(&n.no.to_le_bytes());
                body.extend_from_slice(&n.threshold.to_bits().to_le_bytes());
            }
        }
        let meta = serde_json::to_vec_pretty(&self.info).unwrap_or_default();
        // With the frame's content checksum, a damaged byte in the trees is an error when read,
        // not a silently different classifier.
        let packed = zstd::bulk::Compressor::new(19)
            .and_then(|mut c| {
                c.set_parameter(zstd::zstd_safe::CParameter::ChecksumFlag(true))?;
                c.compress(&body)
            })
            .unwrap_or_default();
        let mut out = Vec::with_capacity(16 + meta.len() + packed.len());
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT.to_le_bytes());
        out.extend_from_slice(&(meta.len() as u32).to_le_bytes());
        out.extend_from_slice(&meta);
        out.extend_from_slice(&(body.len() as u64).to_le_bytes());
        out.extend_from_slice(&packed);
        out
    }

    /// Reads a model file's bytes; every defect is an error saying what is wrong.
    pub fn from_bytes(b: &[u8]) -> Result<Forest, ModelError> {
        if b.len() < 16 || &b[..8] != MAGIC {
            return Err(file("not a dyad classifier model (bad magic bytes)"));
        }
        let u32_at = |o: usize| u32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]);
        let version = u32_at(8);
        if version != FORMAT {
            return Err(file(format!(
                "model format version {version}; this build reads version {FORMAT} (retrain it with `dyad train conflict-classifier`)"
            )));
        }
        let meta_len = u32_at(12) as usize;
        let body_at = 16 + meta_len + 8;
        if b.len() < body_at {
            return Err(file("the model file is truncated in its header"));
        }
        let info: ModelInfo =
            serde_json::from_slice(&b[16..16 + meta_len]).map_err(|e| file(format!("bad model metadata: {e}")))?;
        if info.features != FEATURE_SET {
            return Err(file(format!(
                "the model was trained on features `{}`, this build computes `{FEATURE_SET}`",
                info.features
            )));
        }
        if info.labels.is_empty() || info.labels.len() > 8 {
            return Err(file(format!("bad label list {:?}", info.labels)));
        }
        let mut n8 = [0u8; 8];
        n8.copy_from_slice(&b[16 + meta_len..body_at]);
        let body_len = u64::from_le_bytes(n8) as usize;
        if body_len > 1 << 30 {
            return Err(file(format!("the model claims {body_len} bytes of trees")));
        }
        let body = zstd::bulk::decompress(&b[body_at..], body_len)
            .map_err(|e| file(format!("the model's trees are damaged: {e}")))?;
        if body.len() != body_len {
            return Err(file("the model's trees are truncated"));
        }
        let mut trees = Vec::with_capacity(info.trees);
        let mut o = 0usize;
        let take = |o: &mut usize, n: usize| -> Result<&[u8], ModelError> {
            let s = body
                .get(*o..*o + n)
                .ok_or_else(|| file("the model's trees are truncated"))?;
            *o += n;
            Ok(s)
        };
        for ti in 0..info.trees {
            let count = u32::from_le_bytes(take(&mut o, 4)?.try_into().unwrap_or([0; 4])) as usize;
            if count == 0 || count > body_len / 16 + 1 {
                return Err(file(format!("tree {ti} has {count} nodes")));
            }
            let mut nodes = Vec::with_capacity(count);
            for _ in 0..count {
                let r = take(&mut o, 16)?;
                let node = Node {
                    feature: u16::from_le_bytes([r[0], r[1]]),
                    class: u16::from_le_bytes([r[2], r[3]]),
                    no: u32::from_le_bytes(r[4..8].try_into().unwrap_or([0; 4])),
                    threshold: f64::from_bits(u64::from_le_bytes(r[8..16].try_into().unwrap_or([0; 8]))),
                };
                nodes.push(node);
            }
            // Every walk must end at a leaf: children point forward, features are in range.
            for (i, n) in nodes.iter().enumerate() {
                let ok = if n.feature == LEAF {
                    (n.class as usize) < info.labels.len()
                } else {
                    (n.feature as usize) < N_FEATURES
                        && i + 1 < count
                        && (n.no as usize) > i + 1
                        && (n.no as usize) < count
                };
                if !ok {
                    return Err(file(format!("tree {ti} node {i} is malformed")));
                }
            }
            trees.push(nodes);
        }
        if o != body.len() {
            return Err(file("the model has bytes after its last tree"));
        }
        Ok(Forest { info, trees })
    }

    /// smartcore's own prediction for rows, from a forest grown in one chunk (the test of
    /// the flat copy).
    #[doc(hidden)]
    pub fn smartcore_reference(
        x: &[[f64; N_FEATURES]],
        y: &[u32],
        labels: &[u32],
        n_trees: usize,
        seed: u64,
        rows: &[[f64; N_FEATURES]],
    ) -> Result<(Forest, Vec<u32>), ModelError> {
        let m = matrix(x)?;
        let yv: Vec<u32> = y.to_vec();
        let params = RandomForestClassifierParameters::default()
            .with_n_trees(n_trees as u16)
            .with_seed(seed);
        let model = grow_chunk(&m, &yv, params)?;
        let predicted = model
            .predict(&matrix(rows)?)
            .map_err(|e| smartcore(format!("smartcore could not predict: {e}")))?;
        let trees = flatten(&model, labels)?;
        let info = ModelInfo {
            features: FEATURE_SET.into(),
            labels: labels.to_vec(),
            trees: trees.len(),
            seed,
            trained_by: String::new(),
            provenance: serde_json::Value::Null,
        };
        Ok((Forest { info, trees }, predicted))
    }
}
