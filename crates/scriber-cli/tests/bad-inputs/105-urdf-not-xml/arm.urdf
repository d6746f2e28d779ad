robot: two
links: [base, tool]
