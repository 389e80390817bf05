//! Shell completions and the man page, generated from the clap definitions, so neither can
//! drift from the options the binary takes.

use crate::error::{Error, Result};

/// The completion script of `shell` for the command line `cli` (`cll`).
pub(crate) fn completions(shell: clap_complete::Shell, mut cli: clap::Command) -> Result<String> {
    let mut bytes = Vec::new();
    clap_complete::generate(shell, &mut cli, "cll", &mut bytes);
    String::from_utf8(bytes).map_err(Error::not_text("the completion script is not text"))
}

/// The man page of the command line `cli` (roff, section 1).
pub(crate) fn man_page(cli: clap::Command) -> Result<String> {
    let mut bytes = Vec::new();
    clap_mangen::Man::new(cli).render(&mut bytes).map_err(Error::io("writing the man page"))?;
    String::from_utf8(bytes).map_err(Error::not_text("the man page is not text"))
}
