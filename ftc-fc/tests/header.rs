//! The committed C header is what cbindgen generates from the ABI's source, so C code is
//! compiled against the functions and types the library has.

use std::path::Path;

#[test]
fn the_committed_header_is_cbindgens_output() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).unwrap();
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(dir.join("src/ffi.rs"))
        .with_src(dir.join("src/status.rs"))
        .generate()
        .expect("cbindgen parses the ABI");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let path = dir.join("include/octoftc_fc.h");
    if std::env::var_os("OCTOFTC_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "{} is not cbindgen's output for the ABI; regenerate it with \
         OCTOFTC_BLESS=1 cargo test -p ftc-fc --test header",
        path.display()
    );
}
