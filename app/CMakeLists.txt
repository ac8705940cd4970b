# app targets are added by their issues
