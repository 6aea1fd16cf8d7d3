fn main() {
    eprintln!("adcs-hil: the command-line interface lands with the plant-core issue");
    std::process::exit(2);
}
