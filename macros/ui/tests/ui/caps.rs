fn main() {
    let _ = mcmotion::motion! {
        robot "tests/ui/biped.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        contact left_foot: l_sole on ground, points rectangle(0.16, 0.08), at (0.0, 0.1, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.16, 0.08), at (0.0, -0.1, 0.0);
        phase stand: 0.8 s, 1500 intervals, contacts [left_foot, right_foot];
        phase hold: 0.8 s, 1500 intervals, contacts unchanged;
        constraint com.z in 1e400..1e401;
        options { enclosure: grid(1000000), verifier_samples: 1000000000 };
    };
}
