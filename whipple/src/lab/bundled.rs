//! The bicycles the page offers: the benchmark, BicycleParameters' own set
//! (the files its PyPI package installs), the two-mass skate and the
//! leaning-rider set, embedded in the binary.

macro_rules! bundled {
    ($($name:literal => $path:literal),* $(,)?) => {
        /// (name shown, file name, the file's text).
        pub const BICYCLES: &[(&str, &str, &str)] = &[
            $(($name, $path, include_str!(concat!("../../tests/data/", $path)))),*
        ];
    };
}

bundled! {
    "Benchmark" => "benchmark.txt",
    "Browser" => "bicycleparameters/app-data/BrowserBenchmark.txt",
    "Browserins" => "bicycleparameters/app-data/BrowserinsBenchmark.txt",
    "Crescendo" => "bicycleparameters/app-data/CrescendoBenchmark.txt",
    "Fisher" => "bicycleparameters/app-data/FisherBenchmark.txt",
    "Pista" => "bicycleparameters/app-data/PistaBenchmark.txt",
    "Rigid" => "bicycleparameters/app-data/RigidBenchmark.txt",
    "Silver" => "bicycleparameters/app-data/SilverBenchmark.txt",
    "Yellow" => "bicycleparameters/app-data/YellowBenchmark.txt",
    "Yellowrev" => "bicycleparameters/app-data/YellowrevBenchmark.txt",
    "Two-mass skate" => "bicycleparameters/repository/TmsBenchmark.txt",
    "Leaning rider (Browser and Jason)" => "mooreriderlean2012-browserjason.yml",
}
