# Placeholder: this part lands with its issue.
