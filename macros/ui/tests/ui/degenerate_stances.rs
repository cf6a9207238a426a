fn main() {
    let _ = mcmotion::motion! {
        robot "tests/ui/biped.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        contact toe: l_sole on ground, points [(0.1, 0.0, 0.0), (0.1, 0.05, 0.0)];
        contact heel: r_sole on ground, points [];
        phase fly: 0.3 s, 2 intervals, contacts [];
        phase tiptoe: 0.3 s, 2 intervals, contacts [toe];
        phase drop: 0.3 s, 2 intervals, contacts [];
    };
}
