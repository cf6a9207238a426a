fn main() {
    let _ = mcmotion::motion! {
        robot "tests/ui/biped.urdf";
        stage stand: 0.8 s;
    };
}
