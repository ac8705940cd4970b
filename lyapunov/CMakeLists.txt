# lyapunov targets are added by their issues
