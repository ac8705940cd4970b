# reports targets are added by their issues
