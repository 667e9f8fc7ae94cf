#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| structura_fuzz::run("simplify", data));
