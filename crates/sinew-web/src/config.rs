//! What `sinew serve` is told: which store to show and where to listen.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::path::PathBuf;

use crate::error::WebError;

/// The address the server listens on unless told otherwise: `127.0.0.1`, this machine only.
pub const DEFAULT_HOST: IpAddr = IpAddr::V4(Ipv4Addr::LOCALHOST);

/// The port the server listens on unless told otherwise: 7878.
pub const DEFAULT_PORT: u16 = 7878;

/// How to run the web app.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ServeConfig {
    /// The run store to show (opened read-only, per request). It need not exist yet: until it
    /// does, the app shows an empty list with a hint. Default `sinew.db`.
    pub store: PathBuf,
    /// The address to listen on. Default [`DEFAULT_HOST`] (`127.0.0.1`). Any address that is
    /// not loopback makes the runs readable by everyone who can reach this machine.
    pub host: IpAddr,
    /// The TCP port, `0..=65535`; 0 asks the system for a free one. Default [`DEFAULT_PORT`].
    pub port: u16,
    /// `true` lets the browser write: save creature files (into [`creatures`](Self::creatures))
    /// and start, stop and resume evolutions (into the store). Default `false`: read-only.
    pub allow_edit: bool,
    /// The folder the editor opens creature files from and saves them into. Default none.
    pub creatures: Option<PathBuf>,
}

impl Default for ServeConfig {
    fn default() -> Self {
        Self {
            store: PathBuf::from(sinew_store::DEFAULT_STORE_PATH),
            host: DEFAULT_HOST,
            port: DEFAULT_PORT,
            allow_edit: false,
            creatures: None,
        }
    }
}

impl ServeConfig {
    /// The socket address to bind: `host:port`.
    #[must_use]
    pub fn addr(&self) -> SocketAddr {
        SocketAddr::new(self.host, self.port)
    }

    /// `true` when [`host`](Self::host) is a loopback address (reachable from this machine only).
    #[must_use]
    pub fn is_local(&self) -> bool {
        self.host.is_loopback()
    }
}

/// Reads a `--host` value: an IPv4 or IPv6 address (`127.0.0.1`, `::1`, `0.0.0.0`) or
/// `localhost` (which means `127.0.0.1`). Names are never looked up in DNS.
///
/// # Errors
/// [`WebError::BadHost`] for anything else.
pub fn parse_host(text: &str) -> Result<IpAddr, WebError> {
    let trimmed = text.trim();
    if trimmed.eq_ignore_ascii_case("localhost") {
        return Ok(DEFAULT_HOST);
    }
    let bare = trimmed
        .strip_prefix('[')
        .and_then(|s| s.strip_suffix(']'))
        .unwrap_or(trimmed);
    bare.parse::<IpAddr>().map_err(|_| WebError::BadHost {
        host: text.to_owned(),
    })
}

/// The host names a browser may use to reach a loopback server: `localhost`, `127.0.0.1`
/// (any `127.x.y.z`) and `::1`. Requests naming any other host are refused when the server
/// listens on loopback, which defeats DNS-rebinding attacks from web pages.
pub(crate) fn is_loopback_host_header(value: &str) -> bool {
    let host = if let Some(rest) = value.strip_prefix('[') {
        // [::1]:7878
        rest.split(']').next().unwrap_or("")
    } else {
        value.rsplit_once(':').map_or(value, |(h, _)| h)
    };
    if host.eq_ignore_ascii_case("localhost") {
        return true;
    }
    host.parse::<IpAddr>().is_ok_and(|ip| ip.is_loopback())
}

#[cfg(test)]
mod tests {
    use std::net::Ipv6Addr;

    use super::*;

    #[test]
    fn hosts_parse() {
        assert_eq!(parse_host("localhost").ok(), Some(DEFAULT_HOST));
        assert_eq!(
            parse_host("0.0.0.0").ok(),
            Some(IpAddr::V4(Ipv4Addr::UNSPECIFIED))
        );
        assert_eq!(
            parse_host("[::1]").ok(),
            Some(IpAddr::V6(Ipv6Addr::LOCALHOST))
        );
        assert!(matches!(
            parse_host("example.com"),
            Err(WebError::BadHost { .. })
        ));
    }

    #[test]
    fn loopback_host_headers() {
        for ok in [
            "localhost",
            "localhost:7878",
            "127.0.0.1:1",
            "127.1.2.3",
            "[::1]:80",
        ] {
            assert!(is_loopback_host_header(ok), "{ok}");
        }
        for bad in [
            "evil.example:7878",
            "10.0.0.1",
            "",
            "[fe80::1]:80",
            "localhost.evil",
        ] {
            assert!(!is_loopback_host_header(bad), "{bad}");
        }
    }
}
