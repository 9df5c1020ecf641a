//! The browser's solve worker (see `pickmilp_app::solve::worker`). Natively it has nothing to do:
//! the native app solves on a thread.

#[cfg(target_arch = "wasm32")]
fn main() {
    pickmilp_app::solve::worker::start();
}

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    eprintln!("pickmilp-worker is the browser's solve worker; run `pickmilp-app` natively");
    std::process::exit(2);
}
