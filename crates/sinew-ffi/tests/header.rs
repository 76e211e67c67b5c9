//! The committed header `include/sinew.h` is what cbindgen makes of the
//! sources today (`SINEW_BLESS=1` rewrites it).

use std::path::Path;

#[test]
fn committed_header_is_up_to_date() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    // The version macros come from the crate's version, its one home.
    config.after_includes = Some(format!(
        "\n// The libsinew version this header is for; `sinew_version()` gives the\n\
         // library's own, as SINEW_VERSION: major * 10000 + minor * 100 + patch.\n\
         #define SINEW_VERSION_MAJOR {major}\n\
         #define SINEW_VERSION_MINOR {minor}\n\
         #define SINEW_VERSION_PATCH {patch}\n\
         #define SINEW_VERSION (SINEW_VERSION_MAJOR * 10000 + SINEW_VERSION_MINOR * 100 + SINEW_VERSION_PATCH)",
        major = env!("CARGO_PKG_VERSION_MAJOR"),
        minor = env!("CARGO_PKG_VERSION_MINOR"),
        patch = env!("CARGO_PKG_VERSION_PATCH"),
    ));
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header")
        .write(&mut generated);
    let generated = String::from_utf8(generated).expect("UTF-8 header");
    let path = dir.join("include").join("sinew.h");
    if std::env::var_os("SINEW_BLESS").is_some() {
        std::fs::write(&path, &generated).expect("write include/sinew.h");
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "include/sinew.h is out of date with the Rust sources; regenerate it with SINEW_BLESS=1 cargo test -p sinew-ffi --test header"
    );
}
