//! End-to-end tests of the `dyad` binary: one integration binary, a module per subcommand.

mod cli {
    pub mod check;
    pub mod hostile;
    pub mod live;
    pub mod monitor;
    pub mod robot;
    pub mod run;
    pub mod scenarios;
    pub mod teleop;
    pub mod tidy;
    pub mod trace;
    pub mod train;
    pub mod transport;
    pub mod trials;
    pub mod util;
    pub mod validate;
}
