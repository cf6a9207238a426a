fn main() {
    let _ = mcmotion::motion! {
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
    };
}
