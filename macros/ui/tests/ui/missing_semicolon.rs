fn main() {
    let _ = mcmotion::motion! {
        robot "tests/ui/biped.urdf"
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
    };
}
