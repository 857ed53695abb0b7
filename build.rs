//! Locates the pinned MuJoCo C library and links `runner`, tests and benches against it.
//!
//! Two routes, in order:
//! 1. `MUJOCO_DIR`: a folder with `include/mujoco/mujoco.h` and `lib/libmujoco.so*`.
//! 2. The `mujoco` wheel from the Python package index, fetched with pip as the client, its sha256
//!    checked, and the shared library and headers extracted into a cache under the target dir.
//!
//! An rpath is set so nothing needs `LD_LIBRARY_PATH`. With the `regenerate-bindings` feature the
//! committed `src/mujoco/bindings.rs` is regenerated from the headers with bindgen (needs libclang).

use std::env;
use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

const MUJOCO_VERSION: &str = "3.17.0";
const WHEEL_FILE: &str =
    "mujoco-3.17.0-cp312-cp312-manylinux_2_27_x86_64.manylinux_2_28_x86_64.whl";
const WHEEL_SHA256: &str = "42371356efe53a5f5f73ed03fcb967bdf04048017f80e2fca01e71a360e42da2";
const LIB_SONAME: &str = "libmujoco.so.3.17.0";

fn main() {
    println!("cargo:rerun-if-env-changed=MUJOCO_DIR");
    println!("cargo:rerun-if-env-changed=MUJOCO_CACHE_DIR");
    println!("cargo:rerun-if-changed=build.rs");

    let root = match env::var_os("MUJOCO_DIR") {
        Some(dir) => {
            let dir = PathBuf::from(dir);
            check_layout(&dir)
                .unwrap_or_else(|e| fail(&format!("MUJOCO_DIR={}: {e}", dir.display())));
            dir
        }
        None => fetch_wheel().unwrap_or_else(|e| fail(&e)),
    };
    let lib_dir = root.join("lib");
    let include_dir = root.join("include");

    println!("cargo:rustc-link-search=native={}", lib_dir.display());
    println!("cargo:rustc-link-lib=dylib=mujoco");
    println!("cargo:rustc-link-arg=-Wl,-rpath,{}", lib_dir.display());
    println!("cargo:include={}", include_dir.display());
    println!(
        "cargo:rustc-env=MINIDOG_MUJOCO_LIB_DIR={}",
        lib_dir.display()
    );

    #[cfg(feature = "regenerate-bindings")]
    regenerate_bindings(&include_dir);
}

fn fail(msg: &str) -> ! {
    panic!(
        "\n\nCannot provide MuJoCo {MUJOCO_VERSION}: {msg}\n\
         Either set MUJOCO_DIR to a folder holding include/mujoco/mujoco.h and lib/libmujoco.so*, \
         or make `python3 -m pip` able to download the `mujoco=={MUJOCO_VERSION}` wheel.\n\n"
    )
}

fn check_layout(dir: &Path) -> Result<(), String> {
    if !dir.join("include/mujoco/mujoco.h").is_file() {
        return Err("include/mujoco/mujoco.h not found".into());
    }
    let lib = dir.join("lib");
    let has_lib = fs::read_dir(&lib)
        .map_err(|e| format!("{}: {e}", lib.display()))?
        .filter_map(Result::ok)
        .any(|e| e.file_name().to_string_lossy().starts_with("libmujoco.so"));
    if !has_lib {
        return Err("lib/libmujoco.so* not found".into());
    }
    // The linker wants a plain `libmujoco.so`; a wheel-style install only has the versioned name.
    let plain = lib.join("libmujoco.so");
    if !plain.exists() && lib.join(LIB_SONAME).exists() {
        let out = PathBuf::from(env::var_os("OUT_DIR").unwrap()).join("mujoco-link");
        fs::create_dir_all(&out).map_err(|e| e.to_string())?;
        let link = out.join("libmujoco.so");
        let _ = fs::remove_file(&link);
        std::os::unix::fs::symlink(lib.join(LIB_SONAME), &link).map_err(|e| e.to_string())?;
        println!("cargo:rustc-link-search=native={}", out.display());
    }
    Ok(())
}

/// The cache lives beside the profile folders of the target dir, so `cargo clean` removes it and
/// every profile shares one copy.
fn cache_root() -> PathBuf {
    if let Some(dir) = env::var_os("MUJOCO_CACHE_DIR") {
        return PathBuf::from(dir);
    }
    let out = PathBuf::from(env::var_os("OUT_DIR").unwrap());
    // OUT_DIR = <target>/<profile>/build/<pkg>-<hash>/out
    let target = out.ancestors().nth(4).map(Path::to_path_buf).unwrap_or(out);
    target.join("mujoco-cache")
}

fn fetch_wheel() -> Result<PathBuf, String> {
    let root = cache_root().join(MUJOCO_VERSION);
    let done = root.join(".complete");
    if done.is_file() {
        return Ok(root);
    }
    let download = cache_root().join("download");
    fs::create_dir_all(&download).map_err(|e| format!("{}: {e}", download.display()))?;
    let wheel = download.join(WHEEL_FILE);
    if !wheel.is_file() || sha256_hex(&wheel)? != WHEEL_SHA256 {
        let status = Command::new("python3")
            .args(["-m", "pip", "download", "--no-deps", "--only-binary=:all:"])
            .args([
                "--platform",
                "manylinux_2_28_x86_64",
                "--python-version",
                "3.12",
            ])
            .args([
                "--implementation",
                "cp",
                "--disable-pip-version-check",
                "--quiet",
            ])
            .arg(format!("mujoco=={MUJOCO_VERSION}"))
            .arg("-d")
            .arg(&download)
            .status()
            .map_err(|e| format!("could not run `python3 -m pip`: {e}"))?;
        if !status.success() {
            return Err(format!(
                "`python3 -m pip download mujoco=={MUJOCO_VERSION}` failed ({status})"
            ));
        }
    }
    let digest = sha256_hex(&wheel)?;
    if digest != WHEEL_SHA256 {
        return Err(format!(
            "{WHEEL_FILE} has sha256 {digest}, expected {WHEEL_SHA256}"
        ));
    }
    extract(&wheel, &root)?;
    fs::write(&done, WHEEL_SHA256).map_err(|e| e.to_string())?;
    Ok(root)
}

fn sha256_hex(path: &Path) -> Result<String, String> {
    use sha2::{Digest, Sha256};
    let bytes = fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

/// Extracts `libmujoco.so.3.17.0` into `lib/` (plus the `libmujoco.so` link name) and the public
/// headers into `include/mujoco/`, leaving out `include/mujoco/experimental`.
fn extract(wheel: &Path, root: &Path) -> Result<(), String> {
    let file = fs::File::open(wheel).map_err(|e| e.to_string())?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", wheel.display()))?;
    let staging = root.with_extension("partial");
    let _ = fs::remove_dir_all(&staging);
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| e.to_string())?;
        let name = entry.name().map_err(|e| e.to_string())?.into_owned();
        let dest = if name == format!("mujoco/{LIB_SONAME}") {
            staging.join("lib").join(LIB_SONAME)
        } else if let Some(rel) = name.strip_prefix("mujoco/include/mujoco/") {
            if rel.is_empty() || rel.starts_with("experimental/") || entry.is_dir() {
                continue;
            }
            staging.join("include/mujoco").join(rel)
        } else {
            continue;
        };
        fs::create_dir_all(dest.parent().unwrap()).map_err(|e| e.to_string())?;
        let mut bytes = Vec::with_capacity(entry.size() as usize);
        entry.read_to_end(&mut bytes).map_err(|e| e.to_string())?;
        fs::write(&dest, bytes).map_err(|e| format!("{}: {e}", dest.display()))?;
    }
    if !staging.join("lib").join(LIB_SONAME).is_file()
        || !staging.join("include/mujoco/mujoco.h").is_file()
    {
        return Err(format!("{WHEEL_FILE} lacks {LIB_SONAME} or mujoco.h"));
    }
    std::os::unix::fs::symlink(LIB_SONAME, staging.join("lib/libmujoco.so"))
        .map_err(|e| e.to_string())?;
    let _ = fs::remove_dir_all(root);
    fs::rename(&staging, root).map_err(|e| e.to_string())?;
    Ok(())
}

#[cfg(feature = "regenerate-bindings")]
fn regenerate_bindings(include_dir: &Path) {
    let header = include_dir.join("mujoco/mujoco.h");
    let bindings = bindgen::Builder::default()
        .header(header.to_string_lossy())
        .clang_arg(format!("-I{}", include_dir.display()))
        .allowlist_function("mj_.*|mju_.*|mjv_.*|mjr_.*")
        .allowlist_type("mj.*")
        .allowlist_var("mj.*")
        // mjModel/mjData store enum values as int: plain integer constants fit that.
        .default_enum_style(bindgen::EnumVariation::Consts)
        .prepend_enum_name(false)
        // A Rust panic raised in our log handler unwinds through MuJoCo's frames.
        .override_abi(bindgen::Abi::CUnwind, ".*")
        .layout_tests(false)
        .derive_default(false)
        .generate_comments(false)
        .raw_line("// Generated by bindgen from the MuJoCo 3.17.0 headers; regenerate with")
        .raw_line("// `cargo build --features regenerate-bindings`. Do not edit by hand.")
        .generate()
        .unwrap_or_else(|e| panic!("bindgen failed on {}: {e}", header.display()));
    let dest =
        PathBuf::from(env::var_os("CARGO_MANIFEST_DIR").unwrap()).join("src/mujoco/bindings.rs");
    bindings
        .write_to_file(&dest)
        .unwrap_or_else(|e| panic!("{}: {e}", dest.display()));
}
