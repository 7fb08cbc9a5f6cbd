//! End-to-end tests of the `dyad` binary: one integration binary, a module per subcommand.

mod cli {
    pub mod run;
    pub mod tidy;
    pub mod util;
    pub mod validate;
}
