//! Ctrl-C, SIGTERM, SIGHUP: the outputs still being written are removed, then the process
//! exits with 1. A signal the process inherited as ignored stays ignored: `nohup` ignores
//! SIGHUP, and a shell without job control starts background jobs with SIGINT ignored. Where no
//! handler can be installed, a signal takes its default action and the temporary file stays
//! (never the output's own name: see [`crate::outfile`]).

use crate::output::diag;

/// Installs the handlers: `ctrlc`'s for all three signals where none of them is ignored (on
/// every platform), else on Unix `signal-hook`'s for those that are not (`ctrlc` installs all
/// or none, and refuses when one of them is already ignored).
pub fn install() {
    if ctrlc::try_set_handler(cleanup_and_exit).is_err() {
        #[cfg(unix)]
        install_where_not_ignored();
    }
}

/// `signal-hook`'s handler for those of SIGINT, SIGTERM and SIGHUP the process did not start
/// with ignored (where that is not known: SIGINT and SIGTERM).
#[cfg(unix)]
fn install_where_not_ignored() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let ignored = inherited_ignored();
    let wanted: Vec<i32> = [SIGINT, SIGTERM, SIGHUP]
        .into_iter()
        .filter(|&sig| match ignored {
            Some(mask) => !is_set(mask, sig),
            // not known (no /proc): SIGHUP may be nohup's, leave it alone
            None => sig != SIGHUP,
        })
        .collect();
    if let Ok(mut signals) = signal_hook::iterator::Signals::new(&wanted) {
        let _ = std::thread::Builder::new().name("signals".into()).spawn(move || {
            if signals.forever().next().is_some() {
                cleanup_and_exit();
            }
        });
    }
}

/// Removes the unfinished outputs, says so and exits with 1.
fn cleanup_and_exit() {
    let removed = crate::outfile::remove_unfinished();
    // a progress bar may be on stderr's last line
    let start = if std::io::IsTerminal::is_terminal(&std::io::stderr()) { "\n" } else { "" };
    diag(&format!(
        "{start}interrupted: {removed} unfinished output file{} removed",
        if removed == 1 { "" } else { "s" }
    ));
    std::process::exit(1);
}

/// The signals this process started with ignored: the `SigIgn` mask of `/proc/self/status`
/// (bit `s − 1` for signal `s`; Linux), `None` where there is none to read.
#[cfg(unix)]
fn inherited_ignored() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    parse_sig_ign(&status)
}

/// The `SigIgn:` mask of a `/proc/<pid>/status` text.
#[cfg(unix)]
fn parse_sig_ign(status: &str) -> Option<u64> {
    let line = status.lines().find_map(|l| l.strip_prefix("SigIgn:"))?;
    u64::from_str_radix(line.trim(), 16).ok()
}

/// Whether signal `sig` is in `mask`.
#[cfg(unix)]
fn is_set(mask: u64, sig: i32) -> bool {
    (1..=64).contains(&sig) && mask >> (sig - 1) & 1 == 1
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    #[test]
    fn the_ignored_mask_is_read_from_the_status_text() {
        // nohup in a shell without job control: HUP, INT, QUIT ignored, and PIPE
        let status = "Name:\tserialink\nSigBlk:\t0000000000000000\nSigIgn:\t0000000000001007\nSigCgt:\t0\n";
        let mask = parse_sig_ign(status).unwrap();
        assert!(is_set(mask, 1) && is_set(mask, 2) && is_set(mask, 3) && is_set(mask, 13));
        assert!(!is_set(mask, 15) && !is_set(mask, 0) && !is_set(mask, 65));
        assert_eq!(parse_sig_ign("Name:\tx\n"), None);
        assert_eq!(parse_sig_ign("SigIgn:\tzz\n"), None);
        // this process's own mask reads
        #[cfg(target_os = "linux")]
        assert!(inherited_ignored().is_some());
    }
}
