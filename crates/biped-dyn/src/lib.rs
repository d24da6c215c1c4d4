//! The paper's 9-DOF biped and its hybrid walking simulation.
