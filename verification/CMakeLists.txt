# verification targets are added by their issues
