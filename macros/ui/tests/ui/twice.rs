fn main() {
    let _ = mcmotion::motion! {
        robot "tests/ui/biped.urdf";
        robot "tests/ui/biped.urdf";
    };
}
