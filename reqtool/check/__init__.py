"""Check stage: physics-aware consistency rules over loaded requirement documents."""
