//! What the tests share.

/// The resources the tests' runs share (every plan they keep is a function of its key).
pub fn res() -> &'static dyad_engine::Resources {
    static R: std::sync::OnceLock<dyad_engine::Resources> = std::sync::OnceLock::new();
    R.get_or_init(dyad_engine::Resources::new)
}
